# @package _global_
# experiment=research/orchard_doorstep_strip_twins with the agent one to three steps from a doorstep of its
# strip rooms, not on the fruit room's (curriculum.fresh_kind=orchard_strip_twins, obelisk/tasks/strips.py):
# rooms behind a stone wall across the map, one of them fruit (a poison in a quarter of them), each with one
# diggable door, its killers beside the agent; the other ten slots new open orchards, fruit or poison at even
# odds. The rung between strip rooms entered from the fruit room's doorstep and the angels family's walls,
# which the agent meets from further off and must find the fruit room's door in. Run warm-started from an
# agent that digs into doorstep strip rooms (train.init_agent: weights only, a fresh optimiser and pool).
# Not test-derived: no strip room has a benchmark layout's or the test map's walls, in any symmetry
# (tests/test_strips.py), and its elements are dig_to_trees's.
# Checkpoint rule, fixed before the run: the last episode's weights (1500), under the rule of
# docs/results.md's section "The corner rooms from this machine's start, longer, at another seed, and all
# fruit".
#   python run.py experiment=research/orchard_strip_twins stage=train_agent \
#       train.init_agent=<orchard_doorstep_strip_twins run>/agent_training.pt hydra.run.dir=<d>
defaults:
  - /experiment/research/orchard_doorstep_strip_twins
curriculum:
  fresh_kind: orchard_strip_twins

# @package _global_
# experiment=research/orchard_room_twins_mostly_fruit with its doorstep corner rooms drawn as strip rooms
# entered from the fruit room's doorstep (curriculum.fresh_kind=orchard_doorstep_strip_twins,
# obelisk/tasks/strips.py): rooms behind a stone wall across the map, as on the angels family's maps, one of
# them fruit (a poison in a quarter of them), each with one diggable door, the agent beside the fruit room's
# door and its killers beside it; the other ten slots new open orchards, fruit or poison at even odds.
# From research/drawn_orchard_twins, corner rooms so entered were dug (0.76 of their fruit a real trial) and
# strip rooms entered from one to three steps off were not (0.02, research/strip_room_twins; docs/results.md).
# Is a wall across the map dug when it is met as the corner rooms were, and does that reach the family's
# walls? Run warm-started from research/drawn_orchard_twins at 3000 (train.init_agent: weights only, a fresh
# optimiser and pool). Not test-derived: no strip room has a benchmark layout's or the test map's walls, in
# any symmetry (tests/test_strips.py), and its elements are dig_to_trees's.
# Checkpoint rule, fixed before the run: the last episode's weights at 1500, then at 3000 as the compute
# budget allows, under the rule of docs/results.md's section "Strip rooms entered from the doorstep".
#   python run.py experiment=research/orchard_doorstep_strip_twins stage=train_agent \
#       train.init_agent=<drawn_orchard_twins run>/agent_training.pt hydra.run.dir=<d>
defaults:
  - /experiment/research/orchard_room_twins_mostly_fruit
curriculum:
  fresh_kind: orchard_doorstep_strip_twins

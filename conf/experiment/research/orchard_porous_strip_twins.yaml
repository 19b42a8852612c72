# @package _global_
# experiment=research/orchard_doorstep_strip_twins with the fruit room's front diggable cell by cell at even
# odds (curriculum.fresh_kind=orchard_porous_strip_twins, obelisk/tasks/strips.py porous=True), as the
# porous corner rooms of research/orchard_room_twins_mostly_fruit are, the rest of the wall across the map
# stone. Strip rooms entered from the fruit room's one door were not dug (docs/results.md); is it the one
# door that blocks it? Run warm-started from research/drawn_orchard_twins at 3000 (train.init_agent: weights
# only, a fresh optimiser and pool). Not test-derived: no strip room has a benchmark layout's or the test
# map's walls, in any symmetry (tests/test_strips.py), and its elements are dig_to_trees's.
# Checkpoint rule, fixed before the run: the last episode's weights at 1500, under the rule of
# docs/results.md's section "Strip rooms entered from the doorstep, their fruit room's front porous".
#   python run.py experiment=research/orchard_porous_strip_twins stage=train_agent \
#       train.init_agent=<drawn_orchard_twins run>/agent_training.pt hydra.run.dir=<d>
defaults:
  - /experiment/research/orchard_doorstep_strip_twins
curriculum:
  fresh_kind: orchard_porous_strip_twins

# @package _global_
# experiment=research/orchard_room_twins with its rooms' fruit a poison in a quarter of the rooms, not half
# (curriculum.room_poison=0.25). On orchard_room_twins the doors were not dug (docs/results.md): at even odds,
# digging into a room pays nothing on average until the taste behind it is used. Here it pays (+0.5 a fruit
# on average) before any taste is read, and tasting still tells the poison rooms apart. Not test-derived, as
# the recipe it extends.
# Checkpoint rule, fixed before the run: the last episode's weights (1500), under the rule of
# docs/results.md's section "Orchard rooms whose fruit is mostly good".
#   python run.py experiment=research/orchard_room_twins_mostly_fruit stage=train_agent \
#       train.init_agent=<drawn_orchard_twins run>/agent_training.pt
defaults:
  - /experiment/research/orchard_room_twins
curriculum:
  room_poison: 0.25

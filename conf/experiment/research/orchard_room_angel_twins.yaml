# @package _global_
# experiment=research/orchard_room_twins_mostly_fruit with its twenty fresh slots drawn in thirds: open
# orchards, doorstep fruit rooms (a quarter poison), and angel rooms (obelisk/tasks/angel_rooms.py): angels
# behind pickable doors, the agent at a door, zombies outside, a quarter of the rooms cursed, their angel
# kills costing twice what they pay elsewhere (curriculum.fresh_kind=orchard_room_angel_twins,
# curriculum.room_curse=0.25). The mostly-fruit agent reads a taste behind a door in imagination
# (docs/results.md); the test task asks for the same read of the angels' kill. Here that kill, on maps of
# its own, is the outcome an imagined trial reveals.
# Run warm-started from research/orchard_room_twins_mostly_fruit at 3000 (train.init_agent: weights only,
# a fresh optimiser and pool). Not test-derived: angels, zombies, pickable doors and stone, with no killer,
# fruit tree or cow, so no benchmark family's combination, and nothing built from a test, benchmark or
# probe map (tests/test_angel_rooms.py).
# Checkpoint rule, fixed before the run: the last episode's weights (1500), under the rule of
# docs/results.md's section "Angel rooms, a kill behind a door".
#   python run.py experiment=research/orchard_room_angel_twins stage=train_agent \
#       train.init_agent=<orchard_room_twins_mostly_fruit run at 3000>/agent_training.pt
defaults:
  - /experiment/research/orchard_room_twins_mostly_fruit
curriculum:
  fresh_kind: orchard_room_angel_twins
  room_curse: 0.25

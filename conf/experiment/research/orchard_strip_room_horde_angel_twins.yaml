# @package _global_
# experiment=research/orchard_strip_room_angel_twins with five to eight zombies outside each angel room
# instead of two to four (curriculum.room_zombies=[5,8], obelisk/tasks/angel_rooms.py). Agents trained on
# the usual angel rooms learn to keep away from two to four zombies without freeing the angels, so that
# freeing them is worth little to them in a blessed room, and reading an imagined kill pays little
# (scripts/unseen_angel_rooms.py --opened, docs/results.md). More zombies are harder to keep away from, so
# that the angels' kill is worth more where it pays and costs more where it is cursed. Does a question that
# pays more to answer get the imagined kill read?
# Run warm-started from research/orchard_room_angel_twins's strip-room successor at 1000
# (train.init_agent: weights only, a fresh optimiser and pool). Not test-derived: the angel rooms are
# corner rooms of the curriculum generator's, with no killer (tests/test_angel_rooms.py).
# Checkpoint rule, fixed before the run: the last episode's weights, under the rule of docs/results.md's
# section "Angel rooms with a horde of zombies".
#   python run.py experiment=research/orchard_strip_room_horde_angel_twins stage=train_agent train.episodes=2000 \
#       train.init_agent=<orchard_strip_room_angel_twins run at 1000>/agent_training.pt
defaults:
  - /experiment/research/orchard_strip_room_angel_twins
curriculum:
  room_zombies: [5, 8]

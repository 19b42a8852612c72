# @package _global_
# experiment=research/orchard_room_angel_twins with no angel room cursed (curriculum.room_curse=0): every
# angel's kill pays, so that the agent learns to free the angels before any curse asks it when not to.
# The angel-room agent never frees them: after no thinking it scores -10.6 on blessed rooms, and -4.1 on
# the same rooms with their doors taken away, so freeing would be worth about 6.5 there
# (docs/results.md, "Angel rooms under a strong curse").
# Run warm-started from research/orchard_room_angel_twins at 3000 (train.init_agent: weights only, a
# fresh optimiser and pool), then research/orchard_room_angel_twins_strong_curse from its weights. Not
# test-derived, as its parent (tests/test_angel_rooms.py).
# Checkpoint rule, fixed before the run: the last episode's weights (1000), under the rule of
# docs/results.md's section "Angel rooms under a strong curse".
#   python run.py experiment=research/orchard_room_angel_twins_blessed stage=train_agent train.episodes=1000 \
#       train.init_agent=<orchard_room_angel_twins run at 3000>/agent_training.pt
defaults:
  - /experiment/research/orchard_room_angel_twins
curriculum:
  room_curse: 0.0

# @package _global_
# experiment=research/orchard_room_angel_twins with a curse that asks its question clearly: half the
# angel rooms cursed, and a cursed kill costing four times what it pays elsewhere
# (curriculum.room_curse=0.5, curriculum.room_curse_scale=-4). Under the default curse (a quarter of
# the rooms, each kill costing twice its pay) the best scripted freeing of a cursed room scored -21.8
# against -20.0 for staying and was the worse plan in 5 of 10 rooms; at -4 it scores -25.8 and is the
# worse plan in 9 of 10, while a blessed freeing scores -10.8 (python scripts/unseen_angel_rooms.py
# --plans 10 --envs 200 --curse -4). So reading the imagined kill is worth about 6 on a cursed room.
# Run warm-started from research/orchard_room_angel_twins_blessed, which teaches the freeing first
# (train.init_agent: weights only, a fresh optimiser and pool). Not test-derived, as its parent
# (tests/test_angel_rooms.py).
# Checkpoint rule, fixed before the run: the last episode's weights (1500), under the rule of
# docs/results.md's section "Angel rooms under a strong curse".
#   python run.py experiment=research/orchard_room_angel_twins_strong_curse stage=train_agent \
#       train.init_agent=<orchard_room_angel_twins_blessed run>/agent_training.pt
defaults:
  - /experiment/research/orchard_room_angel_twins
curriculum:
  room_curse: 0.5
  room_curse_scale: -4.0

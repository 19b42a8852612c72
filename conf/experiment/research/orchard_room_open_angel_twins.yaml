# @package _global_
# experiment=research/orchard_room_angel_twins_strong_curse with the angel rooms' doors taken away
# (curriculum.fresh_kind=orchard_room_open_angel_twins): the angels free from the first step, half the
# rooms cursed, a cursed kill costing 8. Behind doors a kill is rare: an agent that frees the angels
# sees about a third of one a real trial, against about two with the doors taken away (docs/results.md),
# so few imagined trials show a kill to read. Here a kill comes in most trials, and in a cursed room the
# agent's choice is where it leads the zombies, which chase it. Is a kill that comes often read in
# imagination?
# Run warm-started from research/orchard_room_angel_twins_blessed (train.init_agent: weights only, a
# fresh optimiser and pool). Not test-derived, as its parent (tests/test_angel_rooms.py).
# Checkpoint rule, fixed before the run: the last episode's weights (1000), under the rule of
# docs/results.md's section "Angel rooms with their doors taken away".
#   python run.py experiment=research/orchard_room_open_angel_twins stage=train_agent train.episodes=1000 \
#       train.init_agent=<orchard_room_angel_twins_blessed run>/agent_training.pt
defaults:
  - /experiment/research/orchard_room_angel_twins_strong_curse
curriculum:
  fresh_kind: orchard_room_open_angel_twins

# @package _global_
# experiment=research/orchard_room_angel_twins with its doorstep fruit rooms drawn as strip rooms
# (curriculum.fresh_kind=orchard_strip_room_angel_twins, obelisk/tasks/strips.py): rooms behind a stone wall
# across the map, one of them fruit (a quarter of them poison), each with one diggable door, the agent one to
# three steps from a doorstep, its killers beside it. The angels family's maps put their rooms so, and the
# agents that read a taste behind a door seldom dig there, even with fruit trees for the angels and no
# zombie: on the validation split, 0.35 a real trial after no thinking and 0.02 an imagined trial, against
# 1.30 on corner rooms reached from as far (scripts/fruit_for_angels.py, docs/results.md). No imagined trial
# that does not dig can show the angels' kill, so the family's causal test and Table 2 cannot move. Does
# digging into such rooms carry over to the family's maps once it is learnt on maps of their own?
# Run warm-started from research/orchard_room_angel_twins at 3000 (train.init_agent: weights only, a fresh
# optimiser and pool). Not test-derived: no strip room has a benchmark layout's or the test map's walls, in
# any symmetry (tests/test_strips.py), and its elements are dig_to_trees's.
# Checkpoint rule, fixed before the run: the last episode's weights (1000), under the rule of
# docs/results.md's section "Rooms behind a wall across the map".
#   python run.py experiment=research/orchard_strip_room_angel_twins stage=train_agent train.episodes=1000 \
#       train.init_agent=<orchard_room_angel_twins run at 3000>/agent_training.pt
defaults:
  - /experiment/research/orchard_room_angel_twins
curriculum:
  fresh_kind: orchard_strip_room_angel_twins

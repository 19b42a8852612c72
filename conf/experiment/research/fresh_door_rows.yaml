# @package _global_
# experiment=research/fresh_doorstep_rooms with its fresh slots drawing door-row maps instead of rooms
# (curriculum.fresh_kind=door_rows; obelisk/tasks/rooms.py): the starting task dig_to_trees drawn anew, a
# whole row or column of doors with fruit trees behind it on one side or two opposite ones, and the agent
# ringed by four to eight killers. dig_to_trees is the one map on which the agents learn to dig; the shipped
# agent harvests 1.24 a real trial there, 0.18 on it transposed and 0.23 on the probe's door-row maps
# (random actions: 0.025). The questions are whether digging is learnt on layouts drawn anew, and whether it
# then carries over to rooms (the probe's one-door and porous rooms) and to the test task's door. Not
# test-derived: no zombie, angel, cow or pickable is on these maps, and nothing is built from a test or
# benchmark map. 3 of the probe's 50 door-row maps are drawn in training (tests/test_research_recipes.py).
# Checkpoint rule, fixed before the run: the last episode's weights. Train 1500 episodes; continue to 3000
# only if the probe's door-row maps are harvested at least 0.5 a real trial with no thinking at 1500; report
# every checkpoint trained, by the commands of docs/results.md's fresh-rooms section and
# scripts/unseen_rooms.py on each kind of map. At 1500 it was 0.219, so the rule stopped the run; it was then
# continued to 3000 as an exploratory run, announced before it ran (docs/results.md).
#   python run.py experiment=research/fresh_door_rows stage=train_agent
defaults:
  - /experiment/research/fresh_doorstep_rooms
curriculum:
  fresh_kind: door_rows

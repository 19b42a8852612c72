# @package _global_
# experiment=zero_shot with five of the pool's twenty slots holding new porous rooms every episode
# (curriculum.fresh_tasks=5, fresh_kind=porous_rooms; obelisk/tasks/rooms.py): a walled room of fruit trees
# in a random corner, its door and each other wall cell at even odds diggable, two to four killers outside,
# nothing else; and the agent's grid re-centred on it, a 9x9 window (agent.net.egocentric_radius=4).
# research/fresh_fruit_rooms, whose rooms had one door and one or two killers, dug into no room at all at
# 1500 episodes (docs/results.md): a near-random policy did not dig in often enough to learn from. Here a
# killer dropped on most of a room's wall digs in, so digging can be learnt on rooms drawn anew; the
# questions are whether it then carries over to one-door rooms it never saw (scripts/unseen_rooms.py), and
# whether the imagined trials then dig the angels' door of maps the agent never trained on. Not
# test-derived: no zombie, angel, cow or pickable is on a porous room, and nothing is built from a test,
# benchmark or probe map (tests/test_research_recipes.py).
# Checkpoint rule, fixed before the run: the last episode's weights, at 1500 and then (whatever 1500 shows)
# at 3000, each reported by the commands of docs/results.md's fresh-rooms section. A continuation to 4500,
# added at 590 episodes, was dropped before any evaluation of 3000 (docs/results.md says why).
#   python run.py experiment=research/fresh_porous_rooms stage=train_agent
defaults:
  - /experiment/zero_shot
agent:
  net:
    egocentric_radius: 4
curriculum:
  fresh_tasks: 5
  fresh_kind: porous_rooms

# @package _global_
# experiment=zero_shot with five of the pool's twenty slots holding new fruit rooms every episode
# (curriculum.fresh_tasks=5, fresh_kind=fruit_rooms; obelisk/tasks/rooms.py): a walled room of fruit trees
# in a random corner behind a diggable door, killers outside, nothing else. research/fresh_rooms_egocentric,
# whose fresh rooms held random elements, dug into no unseen room and no benchmark room at 1500 episodes
# (docs/results.md). Here every fresh room pays for digging its door, so digging into rooms can become a
# skill of rooms in general; the question is whether the imagined trials then dig the angels' door of maps
# the agent never trained on. The flat input, as the paper. Not test-derived: no zombie, angel, cow or
# pickable is on a fruit room, and nothing is built from a test or benchmark map.
# Checkpoint rule, fixed before the run: the last episode's weights (1500), evaluated by the commands of
# docs/results.md's fresh-rooms section. scripts/unseen_rooms.py draws its maps from another seed, so for
# this agent they are new layouts of a trained kind, not a novel task.
#   python run.py experiment=research/fresh_fruit_rooms stage=train_agent
defaults:
  - /experiment/zero_shot
curriculum:
  fresh_tasks: 5
  fresh_kind: fruit_rooms

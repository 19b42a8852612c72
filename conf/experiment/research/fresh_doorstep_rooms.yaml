# @package _global_
# experiment=research/fresh_porous_rooms with its fresh rooms drawn as doorstep rooms
# (curriculum.fresh_kind=doorstep_rooms; obelisk/tasks/rooms.py): porous rooms with the agent beside a door
# and its one to three killers beside the agent. Random actions harvest 0.0004 a trial on porous rooms,
# 0.015 on dig_to_trees and 0.026 on doorstep rooms (scripts/unseen_rooms.py's chance level,
# docs/results.md): here digging in is found by chance as often as on the one starting map where the
# agents learn it. The questions are whether it is then learnt on rooms drawn anew, and whether it carries
# over to rooms whose killers are far (the probe's porous and one-door rooms). Not test-derived: no zombie,
# angel, cow or pickable is on a room, and nothing is built from a test or benchmark map. Doorstep rooms
# have few layouts, so most of the probe's doorstep rooms are drawn in training; its porous and one-door
# rooms never are (tests/test_research_recipes.py).
# Checkpoint rule, fixed before the run: the last episode's weights (1500), reported by the commands of
# docs/results.md's fresh-rooms section and scripts/unseen_rooms.py on each kind of room.
#   python run.py experiment=research/fresh_doorstep_rooms stage=train_agent
defaults:
  - /experiment/research/fresh_porous_rooms
curriculum:
  fresh_kind: doorstep_rooms

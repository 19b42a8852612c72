# @package _global_
# experiment=research/fresh_door_rows with the agent seeing the whole map in its fixed frame, as the paper's
# agent and the shipped one do (agent.net.egocentric_radius=0). Its 9x9 window, centred on the agent, hides
# any cell more than four away, and a door-row map's doors can stand up to seven away; the shipped agent,
# which sees the whole map and never trained on a door-row map, harvests them as well as fresh_door_rows
# did after training on them. The question is whether digging is learnt on layouts drawn anew when the whole
# map is seen. Not test-derived, as fresh_door_rows.
# Checkpoint rule, fixed before the run: the last episode's weights (1500), reported by the commands of
# docs/results.md's fresh-rooms section and scripts/unseen_rooms.py on each kind of map.
#   python run.py experiment=research/fresh_door_rows_whole_map stage=train_agent
defaults:
  - /experiment/research/fresh_door_rows
agent:
  net:
    egocentric_radius: 0

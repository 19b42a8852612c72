# @package _global_
# experiment=research/twins_orchards with the agent's input re-centred on the agent, a 9x9 window
# (agent.net.egocentric_radius=4; obelisk/agent/egocentric.py). On research/twins_orchards the use of an
# imagined taste was learnt on the fruit maps the agent harvests and carried over to no unseen fruit map
# (scripts/lookalike_transfer.py). In the paper's flat input "a tree next to me" is a different input on
# every cell; re-centred it is one, so that a rule learnt on four layouts may hold on a fifth. From the
# centre the window sees the whole world, and so the whole of both probe maps. Not test-derived.
# Checkpoint rule, fixed before the run: the last episode's weights (1500). Compared with
# research/twins_orchards at 1500 by scripts/lookalike_transfer.py (its rule: the poison twin's thinking
# value above 0 with its 95% interval above 0 on orchard_ring and orchard_walled) and by the twins
# section's commands.
#   python run.py experiment=research/twins_orchards_egocentric stage=train_agent
defaults:
  - /experiment/research/twins_orchards
agent:
  net:
    egocentric_radius: 4

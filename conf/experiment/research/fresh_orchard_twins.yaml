# @package _global_
# experiment=research/twins with five of the pool's twenty slots holding new orchards every episode
# (curriculum.fresh_tasks=5, fresh_kind=orchard_twins; obelisk/tasks/orchards.py): open maps of 2-8 fruit
# trees and 0-6 stones on random cells, each one fruit or poison at even odds (Task.fruit_scale=+1 or -1),
# which nothing on the map shows; and the agent's grid re-centred on it, a 9x9 window
# (agent.net.egocentric_radius=4). On twins_orchards(_egocentric) the use of an imagined taste was learnt on
# the few maps it trained on and carried over to no unseen one (docs/results.md). Here no orchard is seen
# twice, so a use that pays on them cannot be a habit of one map. Not test-derived: fruit trees and stone
# only, nothing built from a test, benchmark or probe map.
# Checkpoint rule, fixed before the run: the last episode's weights, at 1500 and then (whatever 1500 shows)
# at 3000, each reported by scripts/lookalike_transfer.py and its rule (the use carries over if the poison
# twin's thinking value is above 0 with its 95% interval above 0 on orchard_ring and orchard_walled, and the
# fruit twin's is not below 0 by such an interval), and by docs/results.md's fresh-rooms section's commands.
#   python run.py experiment=research/fresh_orchard_twins stage=train_agent
defaults:
  - /experiment/research/twins
agent:
  net:
    egocentric_radius: 4
curriculum:
  fresh_tasks: 5
  fresh_kind: orchard_twins

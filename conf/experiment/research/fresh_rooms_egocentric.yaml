# @package _global_
# experiment=zero_shot with five of the pool's twenty slots holding new random tasks every episode, each
# with rooms behind a diggable door (curriculum.fresh_tasks=5, fresh_rooms=1; the curriculum's own
# generator, which refuses every benchmark family's combination), and the agent's grid re-centred on it, a
# 9x9 window (agent.net.egocentric_radius=4). No clean agent digs the angels' door of any benchmark map,
# though it digs the doors of the starting tasks it trained on (docs/results.md): on ten fixed maps, with
# the flat input, digging may be a habit of those maps. Here no room is seen twice, and "a door next to me"
# is one input wherever it is. Not test-derived: nothing is built from a test or benchmark map.
# Checkpoint rule, fixed before the run: the last episode's weights, at 1500 and then at 3000 whatever
# 1500 showed (train.snapshot_every keeps 1500), evaluated by the commands of docs/results.md's twins
# sections: the test task (simulator, blank, none), Table 2, the 8 symmetries, the benchmark's test split,
# and scripts/skill_probe.py. Its question is the issue's goals, and first whether any trial, imagined
# or real, digs the angels' door of a map it never trained on.
#   python run.py experiment=research/fresh_rooms_egocentric stage=train_agent
defaults:
  - /experiment/zero_shot
curriculum:
  fresh_tasks: 5
  fresh_rooms: 1.0
agent:
  net:
    egocentric_radius: 4

# @package _global_
# experiment=research/twins with three more fruit maps and their poison twins (obelisk/tasks/orchards.py):
# on research/twins the agent learnt to taste in imagination and then eat or abstain on fruit_trees, the
# one fruit map it had a twin of, and on no fruit map it never trained on (scripts/lookalike_transfer.py);
# here the imagined taste pays on four layouts, so that using it may become a skill rather than a habit
# of one map. 20 starting tasks, all kept, and 6 evolving slots as in research/twins (26 tasks x 10
# replicas). Not test-derived: fruit trees and stone on maps of their own.
# Checkpoint rule, fixed before the run: the last episode's weights (1500). Compared with research/twins
# at 1500 by scripts/lookalike_transfer.py (its rule: the poison twin's thinking value above 0 with its
# 95% interval above 0 on orchard_ring and orchard_walled) and by the twins section's commands.
#   python run.py experiment=research/twins_orchards stage=train_agent
defaults:
  - /experiment/research/twins
curriculum:
  n_tasks: 26
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_to_trees, dig_to_cows, fruit_trees,
                   angels_kill_zombies, avoid_zombies, cows_not_angels, dig_or_kill,
                   dig_to_trees_poison, fruit_trees_poison, dig_or_kill_poison, angels_kill_zombies_cursed,
                   orchard_diagonal, orchard_diagonal_poison, orchard_lanes, orchard_lanes_poison,
                   orchard_far, orchard_far_poison]
  keep_starting: 20

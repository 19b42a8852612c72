# @package _global_
# experiment=research/fresh_orchard_twins with ten of the pool's twenty slots drawn orchards every episode
# and the other ten the paper's ten starting tasks, kept (curriculum.fresh_tasks=10, keep_starting=10; the
# twins' four look-alikes then hold no slot). With five drawn slots the agent learnt no use of an imagined
# taste in 4500 episodes; with all twenty it used it on new orchards by 1500 (research/drawn_orchard_twins,
# docs/results.md). Here the question is whether the use is learnt beside the paper's skills, and what it
# then does on the test task and the benchmark. Not test-derived: the paper's ten starting tasks and
# orchards of fruit trees and stone, nothing built from a test, benchmark or probe map.
# Checkpoint rule, fixed before the run: the last episode's weights at 1500, reported by
# scripts/unseen_orchards.py under research/drawn_orchard_twins's rule (the poison twin's strict value above
# 0 with its 95% interval above 0, the fruit twin's not below 0 by such an interval), and by the test task
# and the benchmark with the blind control beside.
#   python run.py experiment=research/drawn_orchard_twins_half stage=train_agent
# Staged, from research/drawn_orchard_twins's weights at 3000 (its last, which use the taste on new
# orchards): is the use kept, or lost, once the paper's tasks share the batch, and does it reach the test
# task or the benchmark? The same rule, at 1500 episodes of this recipe (the last weights):
#   python run.py experiment=research/drawn_orchard_twins_half stage=train_agent \
#     train.init_agent=<drawn_orchard_twins run>/agent_training.pt
defaults:
  - /experiment/research/fresh_orchard_twins
curriculum:
  keep_starting: 10
  fresh_tasks: 10

# @package _global_
# experiment=research/drawn_orchard_twins_half with the paper's tasks' larger rewards kept from setting the
# size of the gradient: advantages standardised within each task's replicas (agent.loss.per_task_advantage)
# and the critic's weight 0.01 (agent.loss.critic_coeff). Beside the paper's ten starting tasks, ten drawn
# orchard slots taught no use of an imagined taste in 1500 episodes, and no harvest either, while twenty
# drawn slots alone taught both (docs/results.md). Either the share of the batch or the zombie tasks' returns,
# ten times the orchards', block it: their swings drown a small task's advantage (docs/findings.md, B7) and
# their critic's gradient swamps the policy's on the shared LSTM (B8). Here both are removed and the share is
# kept: if the use is then learnt, the returns blocked it; if not, the share (or what these do not reach). Not
# test-derived: the paper's ten starting tasks and orchards of fruit trees and stone, as the recipe it extends.
# Checkpoint rule, fixed before the run: the last episode's weights at 1500, reported by
# scripts/unseen_orchards.py under research/drawn_orchard_twins's rule (the poison twin's strict value above
# 0 with its 95% interval above 0, the fruit twin's not below 0 by such an interval), and by the test task
# and the benchmark with the blind control beside.
#   python run.py experiment=research/drawn_orchard_twins_half_scaled stage=train_agent
defaults:
  - /experiment/research/drawn_orchard_twins_half
agent:
  loss:
    per_task_advantage: true
    critic_coeff: 0.01

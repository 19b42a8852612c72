# @package _global_
# experiment=research/twins with the imagined trials' entropy bonus three times the real trial's
# (agent.loss.imagined_entropy_scale=3: 0.03 against 0.01). Only the real trial pays, so an imagined
# trial is worth what it tells the real one; on twins, where only trying tells the two maps apart,
# the imagined trials must try plans and the real trial exploit what they found. research/twins
# gave up digging on both dig_to_trees twins (0.04) and used its imagination only where a taste
# is one step away (fruit_trees); here the imagined trials are pushed to keep trying.
# Not test-derived: zero_shot's ten starting tasks and research/twins' four twins, all 14 kept.
# Checkpoint rule, fixed before the run: the last episode's weights (1500). Compared with
# research/twins at the same seed and episodes, by the same commands (docs/results.md).
#   python run.py experiment=research/twins_explore stage=train_agent
defaults:
  - /experiment/research/twins
agent:
  loss:
    imagined_entropy_scale: 3.0

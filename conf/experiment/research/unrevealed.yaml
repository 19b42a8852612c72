# @package _global_
# experiment=zero_shot with imagined trials the agent input cannot tell from the real one
# (thinking.reveal_real_trial=false: each imagined trial shows the real trial's last-trial flag and
# time of episode), in training and evaluation alike. The paper's input reveals the real trial, and
# only its reward trains the agent, so the agent can stop attempting the task while it imagines
# (docs/results.md, "the imagined trials stop trying"); here every trial may be the one that counts.
# Not test-derived: the paper's ten starting tasks, as zero_shot. Checkpoint rule, fixed before the
# run: the last episode's weights. Compared with zero_shot at the same seed and episodes, on the
# benchmark's test split and the test task (simulator, blank and no thinking, Table 2, the 8
# symmetries) and on the starting tasks' imagined and real trials (scripts/skill_probe.py).
#   python run.py experiment=research/unrevealed stage=train_agent
defaults:
  - /experiment/zero_shot
thinking:
  reveal_real_trial: false

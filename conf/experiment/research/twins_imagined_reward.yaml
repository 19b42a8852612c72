# @package _global_
# experiment=research/twins with the imagined trials' (perceived) reward in the loss, at 0.3 of the
# real trial's (agent.loss.imagined_reward_coeff=0.3; the paper's is 0). On research/twins the
# imagined trials stopped tasting and digging (dig_to_trees 0.03), so on the dig_to_trees twins the
# real trial had nothing to read and gave up digging on both; paid a little for what they do, the
# imagined trials keep the real trial's skills, and a twin's taste is there to be read. On the
# test-derived look-alikes this coefficient made the real trial use an imagined taste (docs/findings.md,
# A7); it was never run on a recipe that does not see the test.
# Not test-derived: zero_shot's ten starting tasks and research/twins' four twins, all 14 kept.
# Checkpoint rule, fixed before the run: the last episode's weights (1500), then 3000 whatever 1500
# shows. Compared with research/twins at the same seed and episodes, by the same commands
# (docs/results.md).
#   python run.py experiment=research/twins_imagined_reward stage=train_agent
defaults:
  - /experiment/research/twins
agent:
  loss:
    imagined_reward_coeff: 0.3

# @package _global_
# experiment=zero_shot with the curriculum scored against blank thinking (curriculum.baseline=blank):
# a task's score is its real-trial reward after simulator thinking minus that after blank thinking,
# so the pool keeps the tasks on which the imagined trials are worth something. Not test-derived:
# the paper's ten starting tasks, as zero_shot. Checkpoint rule, fixed before the run: the last
# episode's weights. Compared with zero_shot at the same seed and episodes, on the benchmark's test
# split and the test task (simulator, blank and no thinking, and Table 2).
#   python run.py experiment=research/blank_baseline stage=train_agent
defaults:
  - /experiment/zero_shot
curriculum:
  baseline: blank

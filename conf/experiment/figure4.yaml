# @package _global_
# Figure 4: trial-1 (thinking) and trial-4 (real) reward over training, on the validation maps of the
# paper's family (training never plays a test map: obelisk/train/metrics.py); the training stage
# draws it (figure4.png in the run directory) from its evaluation logs.
#   python run.py experiment=figure4
defaults:
  - override /thinking: simulator
stage: train_agent

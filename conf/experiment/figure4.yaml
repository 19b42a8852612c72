# @package _global_
# Figure 4: trial-1 (thinking) and trial-4 (real) reward on the test task over training; the
# training stage draws it (figure4.png in the run directory) from its evaluation logs.
#   python run.py experiment=figure4
defaults:
  - override /thinking: simulator
stage: train_agent

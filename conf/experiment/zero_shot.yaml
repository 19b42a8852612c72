# @package _global_
# The shipped agent and world model, from scratch in one command: the paper's ten starting tasks (each one
# skill on a map of its own; none is built from a test or benchmark map), then the evolving pool,
# thinking in the simulator; then the world model on the agent's episodes; then every evaluation.
# Checkpoint rule, fixed before the run: train.keep=last, the last episode's weights (nothing is chosen
# on any task).
# 1500 episodes (the 1000 of pre-training, then 500 of the evolving pool): the whole command took 28 min
# on 2 CPU cores (5a0df8e, 2026-12-18; docs/results.md); the cpu preset's 6000 are for a longer budget.
#   python run.py experiment=zero_shot
stage: all
train:
  episodes: 1500
  keep: last

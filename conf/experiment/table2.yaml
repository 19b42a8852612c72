# @package _global_
# Table 2, the causal influence of thinking: the reward for an angel killing a zombie inside the
# imagination only is 2.0, 0.0 or -4.0; P(angel door opened) in the real trial (paper: 0.86, 0.61, 0.25).
#   python run.py -m experiment=table2      (one job per reward; each writes results.json)
defaults:
  - override /thinking: simulator
stage: evaluate
hydra:
  sweeper:
    params:
      thinking.rewards.zombie_killed_by_angel: 2.0,0.0,-4.0

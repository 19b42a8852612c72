# @package _global_
defaults:
  - override /worldmodel: small   # hidden 256/256 instead of the paper's 800/500
# The default on a 2-core CPU: about 2 hours for the agent. Gives up, against the
# paper: batch 500 (20 tasks x 25 replicas) instead of 5000, hidden 128, and
# 300 pre-training episodes instead of 1000 (the compute budget note: a paper-sized
# episode costs ~20 s here).
agent:
  net:
    hidden_size: 128
curriculum:
  n_tasks: 20
  replicas: 25
  pretrain_episodes: 300
  generate_every: 10
train:
  episodes: 3000
  eval_every: 100
  eval_envs: 1000
  checkpoint_every: 50
  log_every: 10
eval:
  n_envs: 5000

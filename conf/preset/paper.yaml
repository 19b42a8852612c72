# @package _global_
# The paper's sizes, for a GPU: batch 5000 (100 tasks x 50 replicas), 1000 pre-training episodes.
agent:
  net:
    hidden_size: 200
curriculum:
  n_tasks: 100
  replicas: 50
  pretrain_episodes: 1000
  generate_every: 10
train:
  episodes: 20000
  eval_every: 250
  eval_envs: 5000
  checkpoint_every: 250
  log_every: 10
eval:
  n_envs: 5000

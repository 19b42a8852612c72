# @package _global_
# Seconds, for tests: a tiny batch and network, a few episodes of every stage.
agent:
  net:
    hidden_size: 16
curriculum:
  n_tasks: 10
  replicas: 2
  pretrain_episodes: 2
  generate_every: 2
train:
  episodes: 4
  eval_every: 2
  eval_envs: 8
  checkpoint_every: 2
  log_every: 1
eval:
  n_envs: 16

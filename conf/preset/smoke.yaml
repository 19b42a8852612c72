# @package _global_
defaults:
  - override /worldmodel: small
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
worldmodel:
  sizes: {hidden_autoencoder: 32, hidden_predictor: 32, latent_bits: 12}
  autoencoder: {steps: 20, batch_size: 32}
  predictor: {steps: 10, batch_size: 4}
  data: {n_tasks: 4, batch: 8, autoencoder_episodes: 8, predictor_episodes: 8, eval_episodes: 8}

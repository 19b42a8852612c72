# The cpu preset's world model: SMALLER than the paper's (hidden 800/500) so that it trains
# on a few CPU cores; the latent stays the paper's 12 bits (4096 latents). Its D also has a
# 3x3 convolution over s_t's planes and learns its bits by cross-entropy (not in the paper):
# with the paper's squared error and no convolution D never learnt how mobs step
# (docs/findings.md; bfb6790, 2026-12-18).
defaults:
  - default
  - _self_
sizes:
  hidden_autoencoder: 256
  hidden_predictor: 256
  latent_bits: 12
  decoder_kernel: 3
autoencoder:
  steps: 6000
  obs_loss: bce
  batch_size: 256
predictor:
  steps: 4000
  batch_size: 32
data:
  n_tasks: 250     # fresh ones per batch of 500: 1000 distinct tasks for E/D and 1000 more for P
  batch: 500
  autoencoder_episodes: 2000
  predictor_episodes: 2000
  eval_episodes: 256

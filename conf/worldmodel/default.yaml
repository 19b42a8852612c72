# The world model (paper, appendix "World model"). Sizes are the paper's; the paper gives no
# learning rates, step counts, batch sizes or data amounts: those below are ours.
sizes:                      # WorldModel(**sizes); checked against a loaded checkpoint
  hidden_autoencoder: 800   # E and D: two residual blocks each
  hidden_predictor: 500     # P: two residual blocks and the LSTM
  latent_bits: 12           # 2**12 = 4096 latents
  decoder_kernel: 0         # not in the paper: D's local convolution over s_t's planes (0: none; nets.py)
autoencoder:                # E and D, trained first (train_autoencoder)
  steps: 50000
  lr: 1.0e-3
  batch_size: 512           # transitions
  reward_weight: 1.0        # loss = obs MSE + reward_weight * reward MSE ("MSE on both")
  obs_loss: mse             # mse (the paper) | bce: the bits' cross-entropy instead (not in the paper)
predictor:                  # P, trained next on E's latents (train_predictor)
  steps: 30000
  lr: 5.0e-4
  batch_size: 64            # whole trials
  grad_clip: 1.0
data:                       # episodes of the trained agent (thinking in the simulator)
  n_tasks: 1000             # fresh random training tasks per collection batch (batch / n_tasks replicas each)
  batch: 5000               # envs per collection batch (n_tasks x replicas)
  autoencoder_episodes: 10000
  predictor_episodes: 10000 # fresh episodes, collected after E and D are trained
  eval_episodes: 1000       # held out, training distribution; as many again on the test task
checkpoint: worldmodel.pt

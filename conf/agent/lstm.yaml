# LSTM actor-critic (obelisk.agent.LSTMActorCritic); input and action sizes come from the env's specs.
net:
  _target_: obelisk.agent.LSTMActorCritic
  hidden_size: 128
  egocentric_radius: 0  # 0: the paper's flat input; r: re-centre the grid on the agent first, a window
                        # of 2r+1 (8 sees all from anywhere; obelisk/agent/egocentric.py)
  sparse_input: true    # the LSTM's input product from the input's ~3% nonzero entries (obelisk/agent/sparse.py):
                        # the same function, float rounding apart; false: nn.LSTM's dense product everywhere
loss:
  entropy_coeff: 0.01
  critic_coeff: 0.5
  advantage: gae        # gae | mc (Monte-Carlo returns, TD(1))
  gamma: 0.99
  lmbda: 1.0
  max_grad_norm: 1.0
  gradient: rollout      # rollout: backpropagate through the (fast) episode's own graph; recompute: play without a
                         # graph, then re-run the LSTM over the episode. Same gradient; with the fast episode and the
                         # sparse input product rollout is ~20% faster on the cpu preset (benchmarks/train_throughput.py)
  per_task_advantage: false     # centre and scale the advantages within each task's replicas: in the mixed pool
                                # the zombie tasks' swings drowned dig_ahead, which alone is learnt in 100
                                # episodes (2069c28, 2026-12-16); on in every shipped training stage
  imagined_reward_coeff: 0.0    # > 0: the loss also counts the imagined trials' (perceived) reward, times this,
                                # so that they learn the real trial's skills; the paper's is 0; not in the paper
  imagined_entropy_scale: 1.0   # the entropy bonus in the imagined trials, times this: > 1 asks them to try more plans
                                # while the real trial, which alone pays, exploits; the paper's is 1; not in the paper
optim:
  _target_: torch.optim.Adam
  _partial_: true
  lr: 1.0e-3

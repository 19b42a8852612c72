# @package _global_
defaults:
  - override /worldmodel: small   # hidden 256/256 instead of the paper's 800/500
# The default on a 2-core CPU. Gives up, against the paper: batch 200 (20 tasks x 10
# replicas) instead of 5000 and hidden 128 (the compute budget note: a paper-sized episode
# costs ~20 s here). A small batch buys many updates: 1.2 to 3.0 s an episode on machines of
# this kind (same code and config; 085c10b, 2819846), and the starting skills are learnt
# within the paper's 1000 pre-training episodes at lr 3e-3 (085c10b, 2026-12-14,
# docs/findings.md). Before 0878cf7 (2026-12-14) this preset was batch 500, lr 1e-3, 300
# pre-training episodes: the first cpu agent (agent ab3699b in docs/findings.md) was trained
# so, with the advantage bug (fixed in 502a27c).
agent:
  net:
    hidden_size: 128
  optim:
    lr: 3.0e-3
curriculum:
  n_tasks: 20
  replicas: 10
  pretrain_episodes: 1000
  generate_every: 10
  # Half the pool stays the starting tasks: without it the generated tasks undid the
  # starting skills within 1500 episodes (085c10b, docs/findings.md).
  keep_starting: 10
train:
  episodes: 6000
  eval_every: 250
  eval_envs: 1000
  checkpoint_every: 50
  log_every: 10
eval:
  n_envs: 5000

env:
  rewards:
    zombie_killed: 2.0
    zombie_killed_by_angel: 2.0
    cow_killed: 1.0
    fruit: 1.0
    zombie_touch: -1.0
  dynamics:
    zombie_chase_p: 0.5
    regrow_steps: 10
agent:
  net:
    _target_: obelisk.agent.LSTMActorCritic
    hidden_size: 128
    egocentric_radius: 0
    forget_bias: null
  loss:
    entropy_coeff: 0.01
    critic_coeff: 0.01
    advantage: gae
    gamma: 0.99
    lmbda: 1.0
    max_grad_norm: 1.0
    reward_scale: 1.0
    advantage_norm: false
    standardize_advantage: false
    per_task_advantage: true
    reward_prediction_coeff: 0.0
    imagined_reward_coeff: 0.0
    mirror_coeff: 0.0
    mirror_teacher: current
    mirror_both_sides: false
    gradient: recompute
  optim:
    _target_: torch.optim.Adam
    _partial_: true
    lr: 0.003
worldmodel:
  sizes:
    hidden_autoencoder: 256
    hidden_predictor: 256
    latent_bits: 12
  autoencoder:
    steps: 6000
    lr: 0.001
    batch_size: 256
    reward_weight: 1.0
  predictor:
    steps: 4000
    lr: 0.0005
    batch_size: 32
    grad_clip: 1.0
  data:
    n_tasks: 250
    batch: 500
    autoencoder_episodes: 2000
    predictor_episodes: 2000
    eval_episodes: 256
  checkpoint: worldmodel.pt
curriculum:
  _target_: obelisk.curriculum.TaskPool
  n_tasks: 20
  replicas: 10
  pretrain_episodes: 1500
  generate_every: 10
  replace_fraction: 0.1
  withheld:
  - zombie
  - angel
  - killer
  baseline: first_trial
  keep_starting: 20
  starting_tasks:
  - pick_and_drop
  - kill_zombies
  - kill_cows
  - dig_ahead
  - dig_the_door
  - cows_not_angels
  - angels_kill_zombies
  - avoid_zombies
  - dig_the_door_near
  - dig_the_door_zombies
  - dig_the_door_zombies_mirror
  - dig_or_kill
  - dig_ahead_poison
  - dig_the_door_near_poison
  - dig_the_door_poison
  - dig_or_kill_poison
  - dig_the_door_zombies_poison
  - dig_the_door_zombies_mirror_poison
  - dig_to_the_angels
  - dig_to_the_angels_mirror
  warmup_episodes: 0
  warmup_tasks:
  - pick_and_drop
  - kill_zombies
  - kill_cows
  - dig_ahead
  - dig_the_door
  - cows_not_angels
  - angels_kill_zombies
  - avoid_zombies
  - free_the_angels_here
  - dig_the_door_near
  - dig_the_door_zombies
  - dig_the_door_zombies_mirror
  warmup_thinking: none
  random_flip: false
thinking:
  mode: simulator
  train_mode: simulator
  n_thinking_trials: 3
  trial_steps: 30
  rewards:
    zombie_killed: null
    zombie_killed_by_angel: null
    cow_killed: null
    fruit: null
    zombie_touch: null
  blank: false
  hide: []
  plan: null
  latent_temperature: 1.0
  binarise: threshold
logger:
  backend: csv
  csv: true
  mode: offline
  project: obelisk
stage: train_agent
seed: 0
device: auto
resume: true
run_dir: ${hydra:runtime.output_dir}
train:
  episodes: 600
  eval_every: 150
  eval_envs: 1000
  checkpoint_every: 50
  log_every: 10
  init_agent: /work/runs/s17_agent.pt
  average_decay: 0.0
  snapshot_every: 150
eval:
  n_envs: 5000
  modes: null
  task_file: null
  pool_file: null
  actions: sample
  agent_checkpoint: ${oc.env:OBELISK_AGENT_CKPT,checkpoints/cpu/agent.pt}
  worldmodel_checkpoint: ${oc.env:OBELISK_WM_CKPT,checkpoints/cpu/worldmodel.pt}

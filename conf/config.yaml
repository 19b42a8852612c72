# Obelisk: `python run.py` runs the whole pipeline (stage=all) on the cpu preset.
# One group per component; presets (conf/preset) set sizes for a machine.
defaults:
  - obelisk_schema       # types and keys (obelisk/schema.py): a typo fails at start
  - _self_
  - env: gridworld
  - agent: lstm
  - worldmodel: default
  - curriculum: default
  - thinking: worldmodel
  - logger: wandb
  - benchmark: default   # stage=benchmark: the held-out families (obelisk/benchmark)
  - preset: cpu          # after the groups, so that it overrides them and the keys below
  - experiment: null     # one of the paper's experiments (conf/experiment), overriding everything

stage: all          # train_agent | train_worldmodel | evaluate | watch | all | benchmark
seed: 0
device: auto        # auto: cuda when present, else cpu
resume: false       # continue from the run directory's last checkpoint (it must exist)
resume_accept_changes: false  # resume even where the settings differ from the checkpoint's (then recorded in resumes.json)
run_dir: ${hydra:runtime.output_dir}

train:
  episodes: 3000         # agent training episodes (set by the preset)
  eval_every: 100        # evaluate on the benchmark's validation maps every N episodes (never a test map)
  eval_envs: 1000        # envs per benchmark family in that evaluation
  checkpoint_every: 50
  log_every: 10
  fast_rollout: true     # play episodes on plain tensors (obelisk/fast_episode.py); false: TorchRL's step loop
  # The checkpoint rule, fixed before the run: which weights agent.pt holds. last: the last episode's.
  # best_validation: those of the evaluation with the best validation score (obelisk.train.metrics).
  keep: last

eval:
  n_envs: 5000
  modes: null            # imaginations to compare side by side, e.g. [worldmodel, simulator, encoded]; null: thinking.mode
  task_file: null        # an ASCII map to evaluate instead of the test task
  pool_file: null        # or a training run's curriculum.json: evaluate on its pool's tasks
  actions: sample        # sample (as in training) | mode: the policy's most likely action, a diagnostic
  agent_checkpoint: ${oc.env:OBELISK_AGENT_CKPT,checkpoints/cpu/agent.pt}
  worldmodel_checkpoint: ${oc.env:OBELISK_WM_CKPT,checkpoints/cpu/worldmodel.pt}

hydra:
  run:
    dir: outputs/${now:%Y-%m-%d}/${now:%H-%M-%S}
  sweep:
    dir: multirun/${now:%Y-%m-%d}/${now:%H-%M-%S}
    subdir: ${hydra.job.num}
  job:
    chdir: false

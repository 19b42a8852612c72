# @package _global_
# experiment=research/lookalike with two cursed twins added to the starting set: the maps
# of free_the_angels_here and angels_kill_zombies where a zombie killed by an angel costs 2
# instead of paying 2 (``<name>_cursed``, Task.angel_kill_scale=-1; obelisk/tasks/development.py).
# Whether to free the angels is then the question only an imagined trial answers, as on the
# test task. The imagined trials' reward is in the loss (not the paper's): without it they
# never learn to try anything (26b456c, 2026-12-17). 21 tasks x 10 replicas.
#   python run.py experiment=research/cursed
# The run of docs/findings.md (c86ff34, 2026-12-17) was warm-started from the imagined-reward
# run of 26b456c:
#   python run.py experiment=research/cursed train.init_agent=<run_dir>/agent_training.pt \
#     curriculum.warmup_episodes=0 curriculum.pretrain_episodes=1500 train.episodes=1500
defaults:
  - /experiment/research/lookalike
agent:
  loss:
    imagined_reward_coeff: 0.3
curriculum:
  n_tasks: 21
  replicas: 10
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror,
                   dig_or_kill, dig_ahead_poison, dig_the_door_near_poison, dig_the_door_poison,
                   dig_or_kill_poison, dig_the_door_zombies_poison, dig_the_door_zombies_mirror_poison,
                   free_the_angels_here_cursed, angels_kill_zombies_cursed]
  keep_starting: 21

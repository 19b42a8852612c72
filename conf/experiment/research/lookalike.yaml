# @package _global_
# experiment=research/zombie_door with dig_or_kill and six look-alike twins added to the
# starting set: the digging tasks with their fruit made poison (``<name>_poison``,
# Task.fruit_scale=-1; obelisk/tasks/development.py). Every earlier starting task can be solved
# from its first observation, so no imagined trial ever paid; a twin can be told from its
# food task only by tasting, which an imagined trial does for free (the positive control,
# scripts/thinking_control.py, learnt this). 19 tasks x 10 replicas.
#   python run.py experiment=research/lookalike
# The run of docs/findings.md (cfea554, 2026-12-17) was warm-started from the zombie_door run
# of cc3d1b7, without the warm-up and without generation events:
#   python run.py experiment=research/lookalike train.init_agent=<run_dir>/agent_1250.pt \
#     curriculum.warmup_episodes=0 curriculum.pretrain_episodes=1500 train.episodes=1500
defaults:
  - /experiment/research/zombie_door
curriculum:
  n_tasks: 19
  replicas: 10
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror,
                   dig_or_kill, dig_ahead_poison, dig_the_door_near_poison, dig_the_door_poison,
                   dig_or_kill_poison, dig_the_door_zombies_poison, dig_the_door_zombies_mirror_poison]
  keep_starting: 19

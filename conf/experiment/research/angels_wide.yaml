# @package _global_
# experiment=research/angels_open with its open maps replaced by the wide ones (both ways
# round, and their cursed twins; obelisk/tasks/development.py). On the open map the agent held the
# doorway (the door block dropped below it, one exit left) and never freed the angels, blessed or
# cursed. On the wide map the doorway has three cells outside it: holding it scores -19.43 at
# best, staying beside it -14.37, freeing the angels -0.54, and cursed about -21 (scripted,
# scripts/test_task_strategies.py). 23 tasks x 10 replicas.
#   python run.py experiment=research/angels_wide
# The run of docs/findings.md (9d1c8fb, 2026-12-17) was warm-started from the angels_open run's
# episode 750:
#   python run.py experiment=research/angels_wide train.init_agent=<run_dir>/agent_750.pt \
#     curriculum.warmup_episodes=0 curriculum.pretrain_episodes=1500 train.episodes=750
defaults:
  - /experiment/research/angels_open
curriculum:
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_wide,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror,
                   dig_or_kill, dig_ahead_poison, dig_the_door_near_poison, dig_the_door_poison,
                   dig_or_kill_poison, dig_the_door_zombies_poison, dig_the_door_zombies_mirror_poison,
                   free_the_angels_wide_mirror, free_the_angels_wide_cursed,
                   free_the_angels_wide_mirror_cursed, angels_kill_zombies_cursed]
  keep_starting: 23

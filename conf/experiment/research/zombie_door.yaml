# @package _global_
# experiment=research/staged with two more starting tasks, the test task's map with fruit
# trees in place of its angels (dig_the_door_zombies) and its mirror image. The staged agent
# digs the test task's door where no zombie is (dig_the_door) but, with zombies about, leaves
# the killer where it lies; these teach digging with them about. Still no zombie + angel +
# killer: angels are behind a diggable door in no training task.
#   python run.py experiment=research/zombie_door
# The run of docs/findings.md (cc3d1b7, 2026-12-16) was warm-started from a staged run's weights,
# without the warm-up:
#   python run.py experiment=research/zombie_door train.init_agent=<run_dir>/agent_training.pt \
#     curriculum.warmup_episodes=0 curriculum.pretrain_episodes=400
defaults:
  - /experiment/research/staged
curriculum:
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror]
  warmup_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                 cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                 dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror]
  keep_starting: 12

# @package _global_
# experiment=research/cursed with free_the_angels_here (and its cursed twin) replaced by the
# open map, both ways round, and their cursed twins (obelisk/tasks/development.py). On the old map
# the agent sealed itself in the doorway (0.00 every trial) and the angels never came out; on
# the open map one carried block cannot seal the doorway, so freeing the angels is the best
# plan (+1.24 against -14.85 for staying, scripted), and under the curse (an angel's kill costs
# 4) the worst (-19.4). Only an imagined trial that frees them tells the two apart, which is
# the test task's question and Table 2's manipulation. 23 tasks x 10 replicas.
#   python run.py experiment=research/angels_open
# The run of docs/findings.md (4f70835, 2026-12-17) was warm-started, as research/cursed's two
# arms were, from the research/lookalike run with the imagined reward in the loss (26b456c):
#   python run.py experiment=research/angels_open train.init_agent=<run_dir>/agent_1500.pt \
#     curriculum.warmup_episodes=0 curriculum.pretrain_episodes=1500 train.episodes=1500
defaults:
  - /experiment/research/cursed
curriculum:
  n_tasks: 23
  replicas: 10
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_open,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror,
                   dig_or_kill, dig_ahead_poison, dig_the_door_near_poison, dig_the_door_poison,
                   dig_or_kill_poison, dig_the_door_zombies_poison, dig_the_door_zombies_mirror_poison,
                   free_the_angels_open_mirror, free_the_angels_open_cursed,
                   free_the_angels_open_mirror_cursed, angels_kill_zombies_cursed]
  keep_starting: 23

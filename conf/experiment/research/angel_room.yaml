# @package _global_
# experiment=research/lookalike with the test task's map minus its zombies, two fruit trees
# among the angels, both ways round (dig_to_the_angels, dig_to_the_angels_mirror;
# obelisk/tasks/development.py). Imagined angels lower the real trial's door (3e301db,
# 2026-12-17): no other starting map with angels and a killer has a door to dig, and after imagined
# angels the agent leaves the killer where it lies. Here the killer pays, by digging into the
# angels' room. Still no zombie + angel + killer. 21 tasks x 10 replicas.
#   python run.py experiment=research/angel_room
# The run of docs/findings.md (c73f158, 2026-12-17) was warm-started from agent 721b596 and ran
# 1200 episodes (to 600, then resume=true); its end is agent 75b3e33 (docs/findings.md), from
# which the test-derived agent's last stage (research/angel_room_no_hideout) starts.
#   git show 721b596:checkpoints/cpu/agent.pt > <agent.pt>
#   python run.py experiment=research/angel_room train.init_agent=<agent.pt> curriculum.warmup_episodes=0 \
#     curriculum.pretrain_episodes=1500 train.episodes=1200 train.eval_every=150 train.eval_envs=1000
defaults:
  - /experiment/research/lookalike
curriculum:
  n_tasks: 21
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror,
                   dig_or_kill, dig_ahead_poison, dig_the_door_near_poison, dig_the_door_poison,
                   dig_or_kill_poison, dig_the_door_zombies_poison, dig_the_door_zombies_mirror_poison,
                   dig_to_the_angels, dig_to_the_angels_mirror]
  keep_starting: 21

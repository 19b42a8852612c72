# @package _global_
# experiment=research/angel_room without free_the_angels_here, the one starting map that
# holds the test map's room of eight angels with zombies, and only as drawn. On the test task as
# drawn agent 75b3e33 is turned away from the door by the imagined angels (hidden while
# thinking: 0.961 against 0.088; 4f74010, 2026-12-18), on the mirror image it is not; the reading is that it takes the
# imagined test task for that map. Still no zombie + angel + killer. 20 tasks x 10 replicas.
#   python run.py experiment=research/angel_room_no_hideout
# Its episode 600 from agent 75b3e33 is the test-derived agent, shipped until d9d567d (docs/test_derived_agent.md).
defaults:
  - /experiment/research/angel_room
curriculum:
  n_tasks: 20
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies,
                   dig_the_door_near, dig_the_door_zombies, dig_the_door_zombies_mirror,
                   dig_or_kill, dig_ahead_poison, dig_the_door_near_poison, dig_the_door_poison,
                   dig_or_kill_poison, dig_the_door_zombies_poison, dig_the_door_zombies_mirror_poison,
                   dig_to_the_angels, dig_to_the_angels_mirror]
  keep_starting: 20

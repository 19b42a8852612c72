# @package _global_
# Pre-train on the test task's own layout, split into two allowed starting tasks
# (dig_the_door: its walls, doors and killer, trees behind one door; free_the_angels_here:
# its angels and zombies, the angels' door pickable, no killer) in place of dig_to_cows and
# fruit_trees, dig_ahead (digging at its easiest) in place of dig_to_trees and
# dig_the_door_near (a step to dig_the_door) in place of dig_or_kill
# (obelisk/tasks/development.py, LAYOUT_STARTING); advantages standardised per task. No training task holds
# zombie + angel + killer, so the test task is still a new combination.
#   python run.py experiment=research/layout
defaults:
  - override /thinking: simulator
stage: train_agent
curriculum:
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                   cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                   dig_the_door_near]
agent:
  loss:
    per_task_advantage: true

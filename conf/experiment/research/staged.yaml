# @package _global_
# The layout set (experiment=research/layout), with two changes:
# - a critic weight of 0.01 instead of 0.5. The critic shares the LSTM, and on the zombie
#   tasks (returns in the tens) its gradient was ~460x the policy's (docs/findings.md,
#   782b8c7), so the LSTM learnt the value alone; at 0.01 every starting skill improved;
# - a warm-up: the first 400 of the 1000 pre-training episodes play the layout set in one
#   real trial (thinking=none, 4x cheaper), then thinking in the simulator as the paper.
#   python run.py experiment=research/staged
defaults:
  - /experiment/research/layout
agent:
  loss:
    critic_coeff: 0.01
curriculum:
  warmup_episodes: 400
  warmup_thinking: none
  warmup_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_ahead, dig_the_door,
                 cows_not_angels, angels_kill_zombies, avoid_zombies, free_the_angels_here,
                 dig_the_door_near]  # = starting_tasks

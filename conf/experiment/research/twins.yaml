# @package _global_
# experiment=zero_shot with look-alike twins of the paper's own starting tasks added: the fruit
# tasks with their fruit made poison (dig_to_trees_poison, fruit_trees_poison, dig_or_kill_poison;
# Task.fruit_scale=-1) and angels_kill_zombies_cursed (an angel's kill costs what it paid). A twin
# looks exactly like its task, so only tasting (or freeing the angels) tells them apart, and an
# imagined trial does that for free: here the imagined trials pay in training, as they must on the
# test task. None of these maps is built from a test or benchmark map (tests/test_benchmark_guard.py).
# The 14 starting tasks stay in the pool (keep_starting); the other 6 of its 20 evolve.
# Checkpoint rule, fixed before the run: the last episode's weights (1500). Compared with zero_shot
# (the shipped agent, same seed and episodes) on the benchmark's test split and the test task
# (simulator, blank and no thinking, Table 2, the 8 symmetries) and, on the twins themselves,
# simulator against blank thinking (scripts/skill_probe.py experiment=research/twins [--blank]).
#   python run.py experiment=research/twins stage=train_agent
defaults:
  - /experiment/zero_shot
curriculum:
  starting_tasks: [pick_and_drop, kill_zombies, kill_cows, dig_to_trees, dig_to_cows, fruit_trees,
                   angels_kill_zombies, avoid_zombies, cows_not_angels, dig_or_kill,
                   dig_to_trees_poison, fruit_trees_poison, dig_or_kill_poison, angels_kill_zombies_cursed]
  keep_starting: 14

# Seconds, for tests: a tiny pool, one pre-training episode, a generation event every episode.
_target_: obelisk.curriculum.TaskPool
n_tasks: 10
replicas: 2
pretrain_episodes: 1
generate_every: 1
replace_fraction: 0.2
withheld: [zombie, angel, killer]
baseline: first_trial
keep_starting: 0       # first slots (the starting tasks) never replaced; 0 = the paper: all can go
starting_tasks: null   # names from obelisk/tasks/library.py and development.py, tiled into the pool; null: the default 10

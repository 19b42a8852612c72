# Control: thinking trials happen but show all-zero observations and rewards, so they tell nothing of
# the task: what is left is the trial count and the time of episode.
mode: simulator
blank: true
hide_imagined_rewards: true

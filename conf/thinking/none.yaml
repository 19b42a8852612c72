# No thinking: one real trial per episode, in training and evaluation (the baseline).
mode: none
train_mode: none
n_thinking_trials: 0
trial_steps: 30
rewards: {}
blank: false
hide: []

# Baseline: thinking trials happen but show blank observations, so nothing can be learned from them.
mode: simulator          # the imagination at evaluation: simulator | worldmodel | encoded | none
train_mode: simulator    # the imagination while training the agent (the paper: simulator)
n_thinking_trials: 3
trial_steps: 30
rewards: {}              # reward overrides inside the imagination only, e.g. {zombie_killed_by_angel: -4.0}
blank: true              # imagined trials show all-zero observations

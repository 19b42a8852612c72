# Thinking in the learned world model at test time; training thinks in the simulator (as in the paper).
mode: worldmodel         # the imagination at evaluation: simulator | worldmodel | encoded | none
train_mode: simulator    # the imagination while training the agent (the paper: simulator)
n_thinking_trials: 3
trial_steps: 30
rewards:                 # inside the imagination only (null: as in env), e.g. thinking.rewards.zombie_killed_by_angel=-4.0
  zombie_killed: null
  zombie_killed_by_angel: null
  cow_killed: null
  fruit: null
  zombie_touch: null
blank: false             # show all-zero observations while thinking (a baseline)
hide: []                 # cells shown as empty while thinking, e.g. [zombie] (evaluation; session 16)
latent_temperature: 1.0  # world-model thinking: P's sampling temperature; 0: its most likely latent (not in the paper)
binarise: moves          # world-model thinking: characters step as D expects (not in the paper; session 22); threshold: D's bits on above 0.5 (the paper)

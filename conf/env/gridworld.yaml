# The world's rules (obelisk.env.rules.Rewards / Dynamics). Per-step reward is clamped to [-10, 10].
rewards:
  zombie_killed: 2.0           # the agent kills a zombie with a killer block
  zombie_killed_by_angel: 2.0  # an angel kills a zombie (thinking.rewards can change it inside the imagination only)
  cow_killed: 1.0              # the agent kills a cow with a killer block
  fruit: 1.0                   # the agent touches a fruit tree
  zombie_touch: -1.0           # per zombie next to the agent, per step
dynamics:
  zombie_chase_p: 0.5          # a zombie steps toward the agent with this probability, else at random
  regrow_steps: 10             # an empty tree bears fruit again after this many steps

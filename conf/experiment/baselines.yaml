# @package _global_
# Baselines: the trained agent thinking in the simulator, against the same agent whose imagined
# trials show blank observations: the gain must come from what is imagined. (The no-thinking
# baseline is another agent: python run.py stage=train_agent thinking=none, then evaluate it.)
#   python run.py experiment=baselines
stage: evaluate
eval:
  modes: [simulator, blank]

# @package _global_
# Figures 5, A1 and A2: P(angel door broken) per trial when thinking in the world model, in the
# simulator and through the autoencoder's true latents, side by side (paper: encoded ~ simulator >
# worldmodel; P = 0.85 in the real trial when thinking in the simulator).
#   python run.py experiment=figure5
stage: evaluate
eval:
  modes: [worldmodel, simulator, encoded]

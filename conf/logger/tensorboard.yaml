# Needs `pip install tensorboard` (the `tensorboard` extra).
backend: tensorboard
csv: true

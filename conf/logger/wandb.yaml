# Weights & Biases, offline by default (sync later with `wandb sync outputs/.../wandb/offline-run-*`).
backend: wandb
mode: offline       # offline | online
project: obelisk
csv: true           # also write CSV under the run directory

"""``python run.py stage=benchmark``: an agent on every family's held-out maps (``obelisk.tasks.families``),
after simulator, blank, blind and no thinking, with each family's causal test; ``report`` writes the tables and plot."""

"""Every closed list of config values, in one bottom module.

The modules that act on a value import its list from here, and ``obelisk.config`` checks
the composed config against the same lists, so a new option is added in one place and
checking a config imports nothing heavy.
"""

STAGES = ("train_agent", "train_worldmodel", "evaluate", "watch", "all", "benchmark")

# Where the agent thinks (``thinking.mode``); ``none`` is one real trial and no thinking.
IMAGINATIONS = ("simulator", "worldmodel", "encoded", "none")
# What ``eval.modes`` may compare: the imaginations, and three controls built on the simulator:
# ``blank`` shows all-zero observations while thinking (its rewards still tell what the unseeing
# actions are paid), ``blind`` shows all-zero observations and rewards, ``decoy`` imagines another task of
# a pool (``eval.pool_file``; obelisk.research.probes).
EVAL_MODES = IMAGINATIONS + ("blank", "blind", "decoy")
TRAIN_THINKING_MODES = ("simulator", "none")  # training never thinks in a learned model

ADVANTAGES = ("gae", "mc")
GRADIENTS = ("rollout", "recompute")  # how the loss gets the LSTM's graph (conf/agent/lstm.yaml)
BASELINES = ("first_trial", "blank")  # a task's score: last trial minus this (obelisk.curriculum)
# What the curriculum's fresh slots draw: the generator's random tasks, fruit rooms of a kind
# (obelisk.tasks.rooms), open fruit maps each fruit or poison at even odds, or half of those and half
# doorstep rooms so twinned (obelisk.tasks.orchards), or thirds of orchards, doorstep rooms and angel rooms
# (obelisk.tasks.angel_rooms), behind pickable doors or with their doors taken away, or with strip rooms
# (rooms behind a wall across the map, obelisk.tasks.strips) for the doorstep rooms, or half orchards and
# half strip rooms entered from the fruit room's doorstep (their front porous or not), or strip rooms alone
ROOM_FRESH_KINDS = {
    "fruit_rooms": "one_door",
    "porous_rooms": "porous",
    "doorstep_rooms": "doorstep",
    "door_rows": "door_rows",
}
FRESH_KINDS = (
    "random",
    *ROOM_FRESH_KINDS,
    "orchard_twins",
    "orchard_room_twins",
    "orchard_room_angel_twins",
    "orchard_room_open_angel_twins",
    "orchard_strip_room_angel_twins",
    "orchard_doorstep_strip_twins",
    "orchard_porous_strip_twins",
    "orchard_strip_twins",
    "strip_room_twins",
)
ACTIONS = ("sample", "mode")  # the agent's actions at evaluation: sampled, or the most likely
BINARISATIONS = ("threshold", "sample", "counts", "moves")  # D's output to bits (worldmodel.binarise)
OBS_LOSSES = ("mse", "bce")  # the autoencoder's loss on the bits (worldmodel.train)
DECODER_KERNELS = (0, 1, 3, 5)  # odd, so that the padding keeps 9x9
# Which weights a training run's agent.pt holds: the last episode's, or those of the training-time
# evaluation (the benchmark's validation split, obelisk.train.metrics) that scored best.
KEEP_RULES = ("last", "best_validation")
LOGGERS = ("wandb", "csv", "tensorboard", "none")
WANDB_MODES = ("offline", "online")

# The cell kinds, as configs name them, in the order of their codes 1..10 (``obelisk.env.cells``).
CELL_NAMES = ("agent", "zombie", "cow", "angel", "stone", "diggable", "pickable", "killer", "fruit_tree", "empty_tree")

# Research probes (obelisk.research)
PLANS = ("angel_door", "cow_door", "kill", "stay")  # scripted imagined trials (research.planned)

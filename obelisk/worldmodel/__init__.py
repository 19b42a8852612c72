"""The world model (paper, appendix "World model") and the envs that think in it.

``nets``: E, D, P and ``WorldModel``; ``data``: whole-trial training data; ``train``:
training and metrics; ``checkpoint``: save/load; ``env.WorldModelEnv`` (``thinking=worldmodel``)
and ``encoded.EncodedEnv`` (``thinking=encoded``) with the simulator's exact specs.
"""

from obelisk.worldmodel.checkpoint import load_worldmodel, save_worldmodel
from obelisk.worldmodel.data import TrialData, check_no_withheld, collect_transitions
from obelisk.worldmodel.encoded import EncodedEnv
from obelisk.worldmodel.env import WorldModelEnv
from obelisk.worldmodel.nets import WorldModel, bits_to_index, index_to_bits
from obelisk.worldmodel.train import evaluate_worldmodel, train_autoencoder, train_predictor

__all__ = [
    "EncodedEnv",
    "TrialData",
    "WorldModel",
    "WorldModelEnv",
    "bits_to_index",
    "check_no_withheld",
    "collect_transitions",
    "evaluate_worldmodel",
    "index_to_bits",
    "load_worldmodel",
    "save_worldmodel",
    "train_autoencoder",
    "train_predictor",
]

"""The gridworld: cell codes, pure batched rules, and the TorchRL env over them."""

from obelisk.env.gridworld import INIT_STATE, GridWorldEnv, WithheldTaskError, check_not_withheld
from obelisk.env.rules import Dynamics, Rewards, World

__all__ = ["INIT_STATE", "Dynamics", "GridWorldEnv", "Rewards", "WithheldTaskError", "World",
           "check_not_withheld"]

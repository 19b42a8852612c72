"""The gridworld: cell codes, pure batched rules, and the TorchRL env over them.

The names below load their module on first use (PEP 562), so that reading a map or checking a
config (``obelisk.env.task``, ``obelisk.config``) does not load TorchRL.
"""

import importlib

_MODULE_OF = {
    "INIT_STATE": "gridworld",
    "GridWorldEnv": "gridworld",
    "WithheldTaskError": "gridworld",
    "check_not_withheld": "gridworld",
    "Dynamics": "rules",
    "Rewards": "rules",
    "World": "rules",
}

__all__ = sorted(_MODULE_OF)


def __getattr__(name: str):
    if name in _MODULE_OF:
        return getattr(importlib.import_module(f"obelisk.env.{_MODULE_OF[name]}"), name)
    raise AttributeError(f"module 'obelisk.env' has no attribute {name!r}")

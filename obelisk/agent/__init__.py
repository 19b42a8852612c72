"""The agent: an LSTM actor-critic built from TorchRL modules."""

from obelisk.agent.checkpoint import load_agent, save_agent
from obelisk.agent.lstm import LSTMActorCritic

__all__ = ["LSTMActorCritic", "load_agent", "save_agent"]

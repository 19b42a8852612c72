"""The agent: an LSTM actor-critic built from TorchRL modules."""

from obelisk.agent.lstm import LSTMActorCritic

__all__ = ["LSTMActorCritic"]

"""The LSTM actor-critic, assembled from TorchRL parts and sized from the env's specs.

The LSTM reads the 837-value agent input and writes ``embed``; a linear policy
head and a linear value head read ``embed``. In a rollout the LSTM steps one
observation at a time (its state travels in the tensordict, reset by
``is_init``). Training keeps the rollout's autograd graph, so the loss reads the
rollout's own ``embed`` and backpropagates through time without a second LSTM
pass (``embed_episodes`` re-runs it in recurrent mode, for a rollout without one).
With ``sparse_input`` (the default) that pass, and the steps of ``obelisk.fast_episode``,
take the input product from the input's nonzero entries (``sparse.py``); TorchRL's
per-step ``LSTMModule`` (``policy``) stays dense.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> base = GridWorldEnv([test_task()], replicas=3)
>>> agent = LSTMActorCritic(base.observation_spec, base.action_spec, hidden_size=16)
>>> env = agent.wrap_env(base)
>>> rollout = env.rollout(5, agent.policy)
>>> rollout["embed"].shape, rollout["action"].shape
(torch.Size([3, 5, 16]), torch.Size([3, 5, 9]))
"""

import contextlib

import torch
from tensordict import TensorDictBase
from tensordict.nn import TensorDictModule, TensorDictSequential
from torch import nn
from torch.backends import mkldnn
from torchrl.envs import Compose, EnvBase, InitTracker, TransformedEnv
from torchrl.modules import LSTMModule, OneHotCategorical, ProbabilisticActor, ValueOperator
from torchrl.modules import set_recurrent_mode

from obelisk.agent.egocentric import EgocentricView
from obelisk.agent.sparse import sparse_lstm


class LSTMActorCritic(nn.Module):
    """Policy (``policy``: LSTM then a one-hot categorical actor) and critic heads over ``embed``."""

    def __init__(
        self,
        observation_spec,
        action_spec,
        hidden_size: int = 128,
        obs_key: str = "observation",
        egocentric_radius: int = 0,
        sparse_input: bool = True,
    ):
        super().__init__()
        obs_size = observation_spec[obs_key].shape[-1]
        n_actions = action_spec.shape[-1]
        self.obs_size, self.n_actions, self.hidden_size = obs_size, n_actions, hidden_size
        # Optional fixed re-centring before the LSTM (``egocentric.py``); 0: the paper's flat input.
        self.view, self.egocentric_radius = None, egocentric_radius
        if egocentric_radius:
            view = EgocentricView(egocentric_radius)
            self.view = TensorDictModule(view, in_keys=[obs_key], out_keys=["lstm_input"])
            obs_key, obs_size = "lstm_input", view.out_size
        self.lstm_input_size = obs_size
        # On CPU, PyTorch's own LSTM kernel runs the pass over whole episodes (forward and backward)
        # about 20% faster than oneDNN's, its default (``benchmarks/train_throughput.py`` times both).
        self.native_sequence_kernel = True
        # The LSTM's input product from the input's nonzero entries (``sparse.py``) in the pass over
        # whole episodes and in the fast episode's steps; TorchRL's per-step LSTMModule stays dense.
        self.sparse_input = sparse_input
        self.lstm = LSTMModule(input_size=obs_size, hidden_size=hidden_size, in_key=obs_key, out_key="embed")
        head = TensorDictModule(nn.Linear(hidden_size, n_actions), in_keys=["embed"], out_keys=["logits"])
        self.actor = ProbabilisticActor(
            head,
            in_keys=["logits"],
            spec=action_spec.clone(),
            distribution_class=OneHotCategorical,
            return_log_prob=True,
        )
        self.critic = ValueOperator(nn.Linear(hidden_size, 1), in_keys=["embed"])
        front = [self.view] if self.view is not None else []
        self.policy = TensorDictSequential(*front, self.lstm, self.actor)

    def wrap_env(self, env: EnvBase) -> TransformedEnv:
        """Add what the LSTM needs: ``is_init`` flags and zero initial recurrent states."""
        return TransformedEnv(env, Compose(InitTracker(), self.lstm.make_tensordict_primer()))

    def embed_episodes(self, rollout: TensorDictBase) -> TensorDictBase:
        """Re-run the LSTM over ``[B, T]`` episodes with gradients, then ``next_embed``."""
        if self.view is not None:
            self.view(rollout)
        if self.sparse_input and self._from_rest(rollout):
            rollout["embed"] = sparse_lstm(self.lstm.lstm, rollout[self.lstm.in_keys[0]])
            return self.next_embed(rollout)
        kernel = (
            mkldnn.flags(enabled=False, deterministic=None, allow_tf32=None, fp32_precision=None)
            if self.native_sequence_kernel
            else contextlib.nullcontext()
        )
        with set_recurrent_mode(True), kernel:
            self.lstm(rollout)
        return self.next_embed(rollout)

    @staticmethod
    def _from_rest(rollout: TensorDictBase) -> bool:
        """Does every row hold one episode from a zero state (what ``sparse_lstm`` runs)?"""
        keys = ("recurrent_state_h", "recurrent_state_c")
        return (
            rollout.batch_dims == 2
            and not rollout["is_init"][:, 1:].any()
            and all(key not in rollout.keys() or not rollout[key][:, 0].any() for key in keys)
        )

    @staticmethod
    def next_embed(rollout: TensorDictBase) -> TensorDictBase:
        """Set ``("next", "embed")``: the following step's embedding; zero after the last step.

        The last step of an episode is terminal (never bootstrapped), so its zero is never used.
        """
        embed = rollout["embed"]
        rollout["next", "embed"] = torch.cat([embed[:, 1:], torch.zeros_like(embed[:, :1])], dim=1)
        return rollout

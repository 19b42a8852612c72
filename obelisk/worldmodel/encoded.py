"""``EncodedEnv``: the true-latent ablation (``thinking=encoded``; paper, appendix "Ablations").

Each step steps the wrapped simulator, then shows the agent D(s_t, a_t, E(s_t, a_t, r_t,
s_t+1)) instead of the true s_t+1: the world model with a perfect next-latent predictor.
s_t is the simulator's true current observation (never the decoded one), so errors do not
compound. The reward is D's too (clamped to [-10, 10]), as thinking in the world model
would perceive it; ``decoded_reward=False`` shows the simulator's reward instead. Door
state, ``world`` and ``initial_state`` are the simulator's (the truth). ``binarise`` turns D's
logits into bits as in ``WorldModelEnv`` (``obelisk.worldmodel.binarise``; ``moves`` steps the
true s_t's characters), so the ablation differs from world-model thinking in the latent alone.

This is a plain ``EnvBase`` rather than a TorchRL ``Transform``: a transform sees only the
observation it produced itself (the decoded one) at the next step, not the true s_t.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> from obelisk.worldmodel.nets import WorldModel
>>> env = EncodedEnv(GridWorldEnv([test_task()], replicas=2), WorldModel(32, 32, latent_bits=4))
>>> env.rollout(3)["next", "binary_obs"].shape
torch.Size([2, 3, 816])
"""

import torch
from tensordict import TensorDictBase
from torchrl.envs import EnvBase

from obelisk.env import cells as C
from obelisk.env import randomness
from obelisk.env.gridworld import GridWorldEnv
from obelisk.choices import BINARISATIONS
from obelisk.worldmodel.binarise import binarise
from obelisk.worldmodel.env import copy_specs
from obelisk.worldmodel.nets import WorldModel


class EncodedEnv(EnvBase):
    """The simulator, seen through the transition autoencoder. Same specs as ``simulator``."""

    batch_locked = True

    def __init__(
        self, simulator: GridWorldEnv, model: WorldModel, decoded_reward: bool = True, binarise: str = "threshold"
    ):
        if binarise not in BINARISATIONS:
            raise ValueError(f"thinking.binarise={binarise!r} is unknown; choose one of {', '.join(BINARISATIONS)}")
        super().__init__(device=simulator.device, batch_size=simulator.batch_size)
        self.binarise, self.rng = binarise, randomness.make_generator(simulator.device, 0)
        copy_specs(self, simulator)
        self.simulator = simulator
        self.model = model.to(self.device).eval()
        self.decoded_reward = decoded_reward
        self.max_steps = simulator.max_steps
        self._true_obs = torch.zeros(*self.batch_size, C.BINARY_SIZE, device=self.device)

    def _set_seed(self, seed: int | None):
        self.simulator.set_seed(seed)
        if seed is not None:
            self.rng.manual_seed(seed)

    @property
    def world(self):
        return self.simulator.world

    def initial_state(self):
        return self.simulator.initial_state()

    def angel_door_open(self) -> torch.Tensor:
        """The simulator's true door state (the shown observation may disagree)."""
        return self.simulator.angel_door_open()

    def has_angel_door(self) -> torch.Tensor:
        return self.simulator.has_angel_door()

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        out = self.simulator.reset(tensordict)  # init_state and _reset pass through
        self._true_obs = out["binary_obs"].clone()
        return out.select(*self.observation_spec.keys(), *self.full_done_spec.keys())

    @torch.no_grad()
    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        nxt = self.simulator.step(tensordict.select("action"))["next"]
        action = tensordict["action"].to(torch.uint8).argmax(-1)
        true_reward = nxt["reward"].view(-1)
        obs_logits, reward, _ = self.model.autoencode(self._true_obs, action, true_reward, nxt["binary_obs"])
        shown = binarise(self.binarise, self._true_obs, obs_logits, self.rng)
        self._true_obs = nxt["binary_obs"].clone()
        reward = reward.clamp(-10.0, 10.0) if self.decoded_reward else true_reward
        out = nxt.select(*self.observation_spec.keys(), *self.full_done_spec.keys()).clone()
        obs = out["observation"]
        obs[:, : C.BINARY_SIZE] = shown
        obs[:, C.PREV_REWARD] = reward
        out["binary_obs"] = obs[:, : C.BINARY_SIZE]
        out["reward"] = reward.view(-1, 1)
        return out

"""``WorldModelEnv``: the world model as a drop-in for the simulator (``thinking=worldmodel``).

Reset computes the true binary observation of the given initial state; each step samples
a latent from P's categorical (with the env's own ``torch.Generator``), decodes it with D,
binarises the observation (at 0.5, the paper's, unless ``binarise`` says otherwise) and
clamps the reward to [-10, 10]. The agent input (837) is filled by the simulator's own
``env_output``.

TorchRL's ``ModelBasedEnvBase`` (and its ``WorldModelEnv``) does not fit: it forces
``batch_locked=False``, carries all state through the tensordict (so P's LSTM state and the
step counter would need state-spec keys the simulator lacks, breaking "exactly the
simulator's specs"), and its ``_set_seed`` ignores the seed.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> sim = GridWorldEnv([test_task()], replicas=2)
>>> env = WorldModelEnv(WorldModel(32, 32, latent_bits=4), like=sim, seed=0)
>>> td = env.reset(TensorDict({INIT_STATE: sim.initial_state()}, batch_size=[2]))
>>> bool((td["binary_obs"] == sim.reset()["binary_obs"]).all())
True
>>> env.rollout(3)["next", "observation"].shape
torch.Size([2, 3, 837])
"""

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.envs import EnvBase

from obelisk.env import cells as C
from obelisk.env import randomness
from obelisk.env import observation
from obelisk.env.agent_input import env_output
from obelisk.env.gridworld import INIT_STATE, GridWorldEnv
from obelisk.env.rules import World
from obelisk.choices import BINARISATIONS
from obelisk.worldmodel.binarise import binarise
from obelisk.worldmodel.nets import WorldModel

DIGGABLE_PLANE = slice((C.DIGGABLE - 1) * C.N_CELLS, C.DIGGABLE * C.N_CELLS)


def copy_specs(target: EnvBase, source: EnvBase) -> None:
    """Give ``target`` exactly ``source``'s observation, action, reward, done and state specs."""
    device = target.device
    target.full_observation_spec = source.full_observation_spec.clone().to(device)
    target.full_action_spec = source.full_action_spec.clone().to(device)
    target.full_reward_spec = source.full_reward_spec.clone().to(device)
    target.full_done_spec = source.full_done_spec.clone().to(device)
    target.full_state_spec = source.full_state_spec.clone().to(device)


def masked(mask: torch.Tensor | None, new: torch.Tensor, old: torch.Tensor, dim: int = 0):
    """``new`` where the per-env ``mask`` (along ``dim``) is set, else ``old``; all ``new`` if None."""
    if mask is None:
        return new
    shape = [1] * new.dim()
    shape[dim] = -1
    return torch.where(mask.view(shape), new, old)


class WorldModelEnv(EnvBase):
    """Imagined trials in the world model, with the specs of the ``like`` simulator.

    Args:
        model: the trained ``WorldModel`` (E is unused here: P samples, D decodes).
        like: the ``GridWorldEnv`` mirrored (batch size, device, specs, ``max_steps``).
        seed: seeds the env's ``torch.Generator`` (latent sampling).
        default_start: the start used by a reset without ``init_state`` (a ``initial_state()``
            TensorDict); defaults to ``like.initial_state()``.
        binarise: how D's output becomes the next observation (``obelisk.worldmodel.binarise``):
            ``threshold`` at 0.5 (the paper), or ``sample``, ``counts``, ``moves`` (not in it).
    """

    batch_locked = True

    def __init__(
        self,
        model: WorldModel,
        like: GridWorldEnv,
        seed: int = 0,
        default_start: TensorDictBase | None = None,
        binarise: str = "threshold",
    ):
        super().__init__(device=like.device, batch_size=like.batch_size)
        copy_specs(self, like)
        self.model = model.to(self.device).eval()
        if binarise not in BINARISATIONS:
            raise ValueError(f"thinking.binarise={binarise!r} is unknown; choose one of {', '.join(BINARISATIONS)}")
        self.max_steps, self.binarise = like.max_steps, binarise
        start = like.initial_state() if default_start is None else default_start
        self.default_start = start.clone().to(self.device)
        batch, hidden = self.batch_size[0], model.sizes["hidden_predictor"]
        self._obs = torch.zeros(batch, C.BINARY_SIZE, device=self.device)
        self._state = tuple(torch.zeros(1, batch, hidden, device=self.device) for _ in range(2))
        self._t = torch.zeros(batch, dtype=torch.long, device=self.device)
        self._start = self.default_start.clone()
        self._set_seed(seed)

    def _set_seed(self, seed: int | None):
        self.rng = randomness.make_generator(self.device, 0 if seed is None else seed)

    # -- the imagined world ----------------------------------------------------
    def initial_state(self) -> TensorDict:
        """The state each env's imagined trial started from (as ``GridWorldEnv.initial_state``)."""
        return self._start.clone()

    def has_angel_door(self) -> torch.Tensor:
        return self._start["doors"].flatten(1).any(1)

    def angel_door_open(self) -> torch.Tensor:
        """``[B]`` bool, the imagined door state: a door cell's diggable bit is off in the predicted obs."""
        diggable = self._obs[:, DIGGABLE_PLANE].view(-1, C.SIZE, C.SIZE) > 0.5
        return (self._start["doors"] & ~diggable).flatten(1).any(1)

    # -- EnvBase -----------------------------------------------------------------
    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        given = None if tensordict is None else tensordict.get(INIT_STATE, None)
        start = self.default_start if given is None else given.to(self.device)
        if "doors" not in start.keys():
            start = start.clone()
            start["doors"] = torch.zeros_like(start["grid"], dtype=torch.bool)
        start = start.select("grid", "carried", "regrow", "doors")
        mask = None if tensordict is None else tensordict.get("_reset", None)
        mask = None if mask is None else mask.view(-1).to(self.device)
        true_obs = observation.binary_observation(World(start["grid"], start["carried"], start["regrow"]))
        self._obs = masked(mask, true_obs, self._obs)
        self._t = masked(mask, torch.zeros_like(self._t), self._t)
        self._state = tuple(masked(mask, torch.zeros_like(s), s, dim=1) for s in self._state)
        self._start = TensorDict(
            {k: masked(mask, v, self._start[k]) for k, v in start.items()},
            batch_size=self.batch_size,
            device=self.device,
        )
        batch = self.batch_size[0]
        zeros = torch.zeros(batch, device=self.device)
        return env_output(
            self._obs,
            zeros,
            torch.zeros(batch, dtype=torch.long, device=self.device),
            self._t,
            self.max_steps,
            with_reward=False,
        )

    def _draw_latent(self, logits: torch.Tensor) -> torch.Tensor:
        """``[B]`` latent indices drawn from P's ``[B, 4096]`` logits, at temperature 1 (the paper)."""
        return randomness.categorical(torch.softmax(logits, dim=-1), self.rng)

    @torch.no_grad()
    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = tensordict["action"].to(torch.uint8).argmax(-1)
        one_hot = self.model.one_hot(action)
        logits, self._state = self.model.predictor(self._obs[:, None], one_hot[:, None], self._state)
        index = self._draw_latent(logits[:, 0].float())
        logits, reward = self.model.decode_logits(self._obs, action, index)
        self._obs = binarise(self.binarise, self._obs, logits, self.rng)
        self._t = self._t + 1
        return env_output(self._obs, reward, action, self._t, self.max_steps)

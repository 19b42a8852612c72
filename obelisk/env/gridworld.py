"""The gridworld as a batch-locked TorchRL ``EnvBase``: a thin wrapper over ``rules``.

>>> from obelisk.tasks import test_task
>>> env = GridWorldEnv(tasks=[test_task()], replicas=2, seed=0)
>>> td = env.reset()
>>> td["observation"].shape, td["binary_obs"].shape
(torch.Size([2, 837]), torch.Size([2, 816]))
>>> td = env.rand_step(td)
>>> td["next", "reward"].shape
torch.Size([2, 1])

Each step returns a fresh observation (16.7 MB at batch 5000). Under glibc's default malloc a
block that large is given back to the system when freed and faulted in again at the next step;
``obelisk.memory.keep_freed_blocks()``, which ``run.py`` calls, keeps it (outside ``run.py``,
call it once before stepping large batches).
"""

from collections.abc import Sequence
from dataclasses import asdict

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Binary, Categorical, Composite, OneHot, Unbounded
from torchrl.envs import EnvBase

from obelisk.env import cells as C
from obelisk.env import randomness
from obelisk.env import rules
from obelisk.env import observation
from obelisk.env.agent_input import agent_fields, step_output
from obelisk.env.rules import Dynamics, Rewards, World, fruit_eaten
from obelisk.env.task import SYMBOL_OF, Task

INIT_STATE = "init_state"  # reset key: a world to start from instead of the task's


class WithheldTaskError(ValueError):
    """A training env was given a task holding the withheld combination."""


def _as_task(task) -> Task:
    return task if isinstance(task, Task) else Task.from_ascii(task)


def as_combinations(withheld) -> list[tuple[str, ...]]:
    """One withheld combination (a list of names) or several (a list of lists), as a list of tuples.

    >>> as_combinations(["zombie", "angel"]), as_combinations([["cow"], ["angel"]]), as_combinations(None)
    ([('zombie', 'angel')], [('cow',), ('angel',)], [])
    """
    withheld = list(withheld or ())
    if all(isinstance(name, str) for name in withheld):
        return [tuple(withheld)] if withheld else []
    return [tuple(str(name) for name in combo) for combo in withheld if combo]


def check_not_withheld(tasks: Sequence[Task], withheld) -> None:
    """Raise WithheldTaskError if any task holds every element of ``withheld`` (one combination),
    or of any of them (a list of combinations)."""
    combos = as_combinations(withheld)
    for i, task in enumerate(tasks):
        for combo in combos:
            if task.contains_all(combo):
                label = task.name or f"#{i}"
                raise WithheldTaskError(
                    f"task {label} contains the withheld combination {'+'.join(combo)}; training tasks must not"
                )


def action_index(one_hot: torch.Tensor) -> torch.Tensor:
    """``[B]`` int64 index of a ``[B, 9]`` one-hot action (the first set entry; 0 if none)."""
    as_bytes = one_hot.view(torch.uint8) if one_hot.dtype == torch.bool else one_hot.to(torch.uint8)
    return as_bytes.max(-1).indices  # max over bytes: faster than argmax


def observe(
    world: World, reward: torch.Tensor, action: torch.Tensor, t: torch.Tensor, max_steps: int, after_step: bool = True
) -> torch.Tensor:
    """The ``[B, 837]`` agent input of a world, built in one fresh buffer (layout in ``cells``).

    The 16 MB of planes (at batch 5000) leave the cache as they are written, so the
    27 values after them are assembled in a small buffer and copied in one pass.
    """
    batch = world.grid.shape[0]
    obs = torch.empty(batch, C.OBS_SIZE, device=world.grid.device)
    observation.binary_planes(world.grid, out=obs[:, : C.CARRIED_SLICE.start])
    tail = torch.cat(
        [observation.carried_one_hot(world.carried), agent_fields(reward, action, t, max_steps, after_step)], dim=1
    )
    obs[:, C.CARRIED_SLICE.start :] = tail
    return obs


class GridWorldEnv(EnvBase):
    """``len(tasks) * replicas`` worlds stepped in parallel; env ``i`` plays ``tasks[i // replicas]``.

    Args:
        tasks: Task objects or ASCII maps.
        replicas: copies of each task in the batch.
        seed: seeds the env's ``torch.Generator`` (mob moves, flips).
        rewards, dynamics: ``Rewards``/``Dynamics`` or dicts of their fields.
        max_steps: steps until ``truncated`` (one trial).
        random_flip: at each new episode, flip each env left-right with probability 1/2.
        withheld: element names no task may hold all of (training mode), or a list of such
            combinations; None allows all.
    """

    batch_locked = True

    def __init__(
        self,
        tasks,
        replicas: int = 1,
        seed: int = 0,
        device="cpu",
        rewards: Rewards | dict | None = None,
        dynamics: Dynamics | dict | None = None,
        max_steps: int = 30,
        random_flip: bool = False,
        withheld: Sequence[str] | Sequence[Sequence[str]] | None = None,
    ):
        tasks = [_as_task(t) for t in tasks]
        if not tasks or replicas < 1:
            raise ValueError(
                f"GridWorldEnv needs at least one task and replicas >= 1, got "
                f"{len(tasks)} tasks and replicas={replicas}"
            )
        check_not_withheld(tasks, withheld)
        batch = len(tasks) * replicas
        super().__init__(device=device, batch_size=torch.Size([batch]))
        self.tasks, self.replicas, self.withheld = tasks, replicas, withheld
        self.rewards = rewards if isinstance(rewards, Rewards) else Rewards(**(rewards or {}))
        self.dynamics = dynamics if isinstance(dynamics, Dynamics) else Dynamics(**(dynamics or {}))
        self.max_steps, self.random_flip = max_steps, random_flip
        self._task_world, self._task_doors = self._tasks_to_world(tasks, replicas)
        self._world = self._initial = self._task_world
        self._doors = self._initial_doors = self._task_doors
        self._t = torch.zeros(batch, dtype=torch.long, device=self.device)
        self._flipped = torch.zeros(batch, dtype=torch.bool, device=self.device)
        scales = torch.tensor([t.reward_scale for t in tasks], dtype=torch.float32)
        self._reward_scale = scales.repeat_interleave(replicas).to(self.device)  # Task.reward_scale
        fruit = torch.tensor([t.fruit_scale for t in tasks], dtype=torch.float32)
        self._fruit_extra = ((fruit - 1.0) * self.rewards.fruit).repeat_interleave(replicas).to(self.device)
        angels = torch.tensor([t.angel_kill_scale for t in tasks], dtype=torch.float32)
        self._angel_kill_extra = (
            ((angels - 1.0) * self.rewards.zombie_killed_by_angel).repeat_interleave(replicas).to(self.device)
        )
        self._make_specs(batch)
        self._set_seed(seed)

    def _tasks_to_world(self, tasks, replicas):
        grid = torch.stack([t.grid() for t in tasks]).repeat_interleave(replicas, 0)
        doors = torch.zeros(len(tasks), C.SIZE, C.SIZE, dtype=torch.bool)
        for i, task in enumerate(tasks):
            for r, c in task.angel_doors():
                doors[i, r, c] = True
        grid = grid.to(self.device)
        world = World(
            grid,
            torch.zeros(grid.shape[0], dtype=torch.uint8, device=self.device),
            ((grid == C.EMPTY_TREE) * self.dynamics.regrow_steps).to(torch.uint8),
        )
        return world, doors.repeat_interleave(replicas, 0).to(self.device)

    def _make_specs(self, batch: int) -> None:
        shape = torch.Size([batch])
        self.observation_spec = Composite(
            observation=Unbounded(shape=(batch, C.OBS_SIZE), dtype=torch.float32, device=self.device),
            binary_obs=Binary(n=C.BINARY_SIZE, shape=(batch, C.BINARY_SIZE), dtype=torch.float32, device=self.device),
            shape=shape,
            device=self.device,
        )
        self.action_spec = OneHot(C.N_ACTIONS, shape=(batch, C.N_ACTIONS), device=self.device)
        self.reward_spec = Unbounded(shape=(batch, 1), device=self.device)
        done = Categorical(2, shape=(batch, 1), dtype=torch.bool, device=self.device)
        self.done_spec = Composite(
            done=done, terminated=done.clone(), truncated=done.clone(), shape=shape, device=self.device
        )

    def _set_seed(self, seed: int | None):
        self.rng = randomness.make_generator(self.device, 0 if seed is None else seed)

    # -- state ---------------------------------------------------------------
    @property
    def world(self) -> World:
        """The current world of every env."""
        return self._world

    def initial_state(self) -> TensorDict:
        """Each env's start of episode, to hand to another env's ``reset`` (key ``init_state``)."""
        return TensorDict(
            dict(self._initial._asdict(), doors=self._initial_doors), batch_size=self.batch_size, device=self.device
        )

    def angel_door_open(self) -> torch.Tensor:
        """``[B]`` bool: has any cell of the angels' door been destroyed? (False without one)."""
        return (self._doors & (self._world.grid != C.DIGGABLE)).flatten(1).any(1)

    def flipped(self) -> torch.Tensor:
        """``[B]`` bool: does each env's episode play its task's mirror image (``random_flip``)?
        False after a reset from a given ``init_state``."""
        return self._flipped

    def has_angel_door(self) -> torch.Tensor:
        return self._doors.flatten(1).any(1)

    def render(self, i: int = 0) -> str:
        """Env ``i`` as the 9-line ASCII map of ``obelisk.tasks`` (the carried block is not shown)."""
        return "".join("".join(SYMBOL_OF[int(v)] for v in row) + "\n" for row in self._world.grid[i])

    # -- EnvBase -------------------------------------------------------------
    def _fresh_start(self) -> tuple[World, torch.Tensor, torch.Tensor]:
        if not self.random_flip:
            return self._task_world, self._task_doors, torch.zeros_like(self._flipped)
        flip = randomness.uniform(self.batch_size, self.rng, self.device) < 0.5
        mirror = lambda x: torch.where(flip.view(-1, 1, 1), x.flip(-1), x)  # noqa: E731
        world = self._task_world
        return World(mirror(world.grid), world.carried, mirror(world.regrow)), mirror(self._task_doors), flip

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        given = None if tensordict is None else tensordict.get(INIT_STATE, None)
        if given is not None:
            start = World(given["grid"], given["carried"], given["regrow"])
            doors = given.get("doors", torch.zeros_like(given["grid"], dtype=torch.bool))
            flip = torch.zeros_like(self._flipped)
        else:
            start, doors, flip = self._fresh_start()
        mask = None if tensordict is None else tensordict.get("_reset", None)
        if mask is None:
            self._initial, self._initial_doors, self._flipped = start, doors, flip
            self._t = torch.zeros_like(self._t)
        else:
            pick = lambda new, old: torch.where(mask.view(-1, *[1] * (new.dim() - 1)), new, old)  # noqa: E731
            self._initial = World(*(pick(n, o) for n, o in zip(start, self._initial)))
            self._initial_doors = pick(doors, self._initial_doors)
            self._flipped = pick(flip, self._flipped)
            self._t = pick(torch.zeros_like(self._t), self._t)
        self._world = (
            World(*(pick(n, o) for n, o in zip(self._initial, self._world))) if mask is not None else self._initial
        )
        self._doors = self._initial_doors
        zeros = torch.zeros(self.batch_size, device=self.device)
        return self._output(
            zeros, torch.zeros(self.batch_size, dtype=torch.long, device=self.device), with_reward=False
        )

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        action = action_index(tensordict["action"])
        return self._output(self.advance(action), action)

    def advance(self, action: torch.Tensor) -> torch.Tensor:
        """Step every env by its ``[B]`` int64 action index on plain tensors (what ``_step`` does,
        without the TensorDict output); returns the ``[B]`` float32 reward."""
        draws = rules.sample_draws(self.rng, self.batch_size[0], self.device)
        self._world, reward, kills = rules.step_counting_angel_kills(
            self._world, action, draws, self.rewards, self.dynamics
        )
        eaten = fruit_eaten(self._world, self.dynamics.regrow_steps)
        reward = (reward + self._fruit_extra * eaten + self._angel_kill_extra * kills) * self._reward_scale
        self._t = self._t + 1
        return reward

    def _output(self, reward: torch.Tensor, action: torch.Tensor, with_reward: bool = True):
        obs = observe(self._world, reward, action, self._t, self.max_steps, with_reward)
        return step_output(obs, reward, self._t, self.max_steps, with_reward)

    def settings(self) -> dict:
        """The rules' constants, for logs and manifests."""
        return {
            "rewards": asdict(self.rewards),
            "dynamics": asdict(self.dynamics),
            "max_steps": self.max_steps,
            "random_flip": self.random_flip,
        }

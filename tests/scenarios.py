"""Helpers for hand-built scenarios: worlds from ASCII, crafted mob draws, scripted env runs."""

from textwrap import dedent

import torch
from tensordict import TensorDict

from obelisk.env import INIT_STATE, GridWorldEnv, rules
from obelisk.env import cells as C
from obelisk.env.rules import Dynamics, Rewards, World
from obelisk.tasks import Task

# Action indices.
NOOP, UP, DOWN, LEFT, RIGHT, DROP_UP, DROP_DOWN, DROP_LEFT, DROP_RIGHT = range(9)
NEVER_CHASE = ((1 << 13) - 1) << rules.CHASE_SHIFT  # the largest uniform: no chase below p = 1


def ascii_map(text: str) -> str:
    """A map written indented in a test, as ``render`` gives it."""
    return dedent(text).strip("\n") + "\n"


def world_of(text: str, carried: int = C.EMPTY, regrow_steps: int = 10) -> World:
    """A batch of one world from a map (empty trees start with ``regrow_steps`` to wait)."""
    grid = Task.from_ascii(text).grid()[None]
    regrow = ((grid == C.EMPTY_TREE) * regrow_steps).to(torch.uint8)
    return World(grid, torch.tensor([carried], dtype=torch.uint8), regrow)


def render(world: World, i: int = 0) -> str:
    return Task(tuple(tuple(row) for row in world.grid[i].tolist())).to_ascii()


def draws(moves: dict | None = None, chase: dict | None = None) -> torch.Tensor:
    """Draws for one env: ``moves[(r, c)] = direction`` (0 up, 1 down, 2 left, 3 right) without
    a chase; ``chase[(r, c)] = coin`` (1: horizontal first) for a zombie that chases if p > 0.
    Cells not named move up and never chase."""
    out = torch.full((1, C.SIZE, C.SIZE), NEVER_CHASE, dtype=torch.int16)
    for (r, c), direction in (moves or {}).items():
        out[0, r, c] = NEVER_CHASE | direction
    for (r, c), coin in (chase or {}).items():
        out[0, r, c] = coin << 1
    return out


def make_env(
    text: str, carried: int = C.EMPTY, rewards: Rewards = Rewards(), dynamics: Dynamics = Dynamics(), seed: int = 0
) -> GridWorldEnv:
    """A one-env GridWorldEnv on the map, reset, carrying ``carried``."""
    env = GridWorldEnv([Task.from_ascii(text)], seed=seed, rewards=rewards, dynamics=dynamics, max_steps=1000)
    start = env.initial_state()
    start["carried"] = torch.tensor([carried], dtype=torch.uint8)
    env.reset(TensorDict({INIT_STATE: start}, batch_size=[1]))
    return env


def play(env: GridWorldEnv, actions) -> list[float]:
    """Step env 0 through ``actions`` (indices); the rewards, one per step."""
    rewards = []
    for action in actions:
        one_hot = torch.nn.functional.one_hot(torch.tensor([action]), C.N_ACTIONS).bool()
        out = env.step(TensorDict({"action": one_hot}, batch_size=env.batch_size))
        rewards.append(float(out["next", "reward"][0]))
    return rewards

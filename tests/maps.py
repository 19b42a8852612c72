"""Random maps and starts for the tests: many mobs, blocks and trees, agents on borders and corners."""

import random

import torch

from obelisk.env import cells as C
from obelisk.env.rules import World
from obelisk.tasks import Task

# Cell kinds and their weights in a random map (agent placed separately).
CODES = (C.EMPTY, C.ZOMBIE, C.COW, C.ANGEL, C.STONE, C.DIGGABLE, C.PICKABLE, C.KILLER, C.TREE, C.EMPTY_TREE)
WEIGHTS = (30, 12, 6, 6, 6, 5, 6, 6, 6, 6)
LAST = C.SIZE - 1
CORNERS = ((0, 0), (0, LAST), (LAST, 0), (LAST, LAST))
BORDERS = ((0, 4), (4, 0), (LAST, 4), (4, LAST))


def random_task(rng: random.Random, agent_at: tuple | None = None, name: str = "") -> Task:
    """A dense random map; the agent at ``agent_at`` or at a random cell."""
    rows = [[rng.choices(CODES, WEIGHTS)[0] for _ in range(C.SIZE)] for _ in range(C.SIZE)]
    r, c = agent_at if agent_at is not None else (rng.randrange(C.SIZE), rng.randrange(C.SIZE))
    rows[r][c] = C.AGENT
    return Task(tuple(tuple(row) for row in rows), name)


def random_tasks(rng: random.Random, n: int) -> list[Task]:
    """``n`` random maps, the first ones with the agent in each corner and on each border."""
    spots = list(CORNERS + BORDERS)
    return [random_task(rng, spots[i] if i < len(spots) else None, f"random{i}") for i in range(n)]


def random_start(world: World, rng: random.Random, regrow_steps: int) -> World:
    """``world`` with a random carried block (none, pickable or killer) and random regrow timers."""
    batch = world.grid.shape[0]
    carried = torch.tensor([rng.choice((C.EMPTY, C.PICKABLE, C.KILLER)) for _ in range(batch)], dtype=torch.uint8)
    timers = torch.tensor(
        [rng.randrange(regrow_steps + 1) for _ in range(world.grid.numel())], dtype=torch.uint8
    ).view_as(world.grid)
    regrow = torch.where(world.grid == C.EMPTY_TREE, timers, torch.zeros_like(timers))
    return World(world.grid.clone(), carried, regrow)

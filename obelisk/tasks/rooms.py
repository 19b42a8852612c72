"""Fruit rooms: one walled room of fruit trees in a corner, its one door diggable, killers outside.

The trees are reached only by digging the door with a killer: the skill of the starting task
``dig_to_trees`` (doors on the map's edge rows), on layouts drawn anew. The room is one of the
curriculum generator's corner rooms (``obelisk.tasks.generate.CORNER_ROOMS``: four shapes, every
door); the agent and one or two killers stand on random open cells, and nothing else is on the map:
no zombie, angel, cow or pickable, so no benchmark family's combination and no benchmark map.
``curriculum.fresh_kind=fruit_rooms`` trains on them; ``scripts/unseen_rooms.py`` probes them.

>>> tasks = fruit_rooms(3, torch.Generator().manual_seed(1))
>>> [t.name for t in tasks], {frozenset(t.elements()) for t in tasks} == {frozenset(ELEMENTS)}
(['room0', 'room1', 'room2'], True)
"""

import torch

from obelisk.env import cells as C
from obelisk.tasks.generate import CORNER_ROOMS
from obelisk.tasks.task import Task

ELEMENTS = ("agent", "stone", "diggable", "fruit_tree", "killer")


def fruit_room(generator: torch.Generator, name: str) -> Task:
    """One map: a corner room of fruit trees behind a diggable door; the agent and 1-2 killers outside."""
    corner = int(torch.randint(CORNER_ROOMS.shape[0], (1,), generator=generator))
    shape = int(torch.randint(CORNER_ROOMS.shape[1], (1,), generator=generator))
    wall, interior, door = CORNER_ROOMS[corner, shape]
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[interior], grid[door] = C.STONE, C.TREE, C.DIGGABLE
    open_cells = (~(wall | interior | door)).nonzero().squeeze(1)
    n_killers = 1 + int(torch.randint(2, (1,), generator=generator))
    cells = open_cells[torch.randperm(len(open_cells), generator=generator)[: 1 + n_killers]]
    grid[cells[0]], grid[cells[1:]] = C.AGENT, C.KILLER
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return Task(rows, name=name)


def fruit_rooms(n: int, generator: torch.Generator, prefix: str = "room") -> list[Task]:
    """``n`` distinct fruit rooms named ``f"{prefix}{i}"``; deterministic given ``generator``."""
    tasks, seen = [], set()
    while len(tasks) < n:
        task = fruit_room(generator, f"{prefix}{len(tasks)}")
        if task.rows not in seen:
            seen.add(task.rows)
            tasks.append(task)
    return tasks

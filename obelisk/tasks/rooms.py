"""Fruit rooms: one walled room of fruit trees in a corner, its one door diggable, killers outside.

The trees are reached only by digging the door with a killer: the skill of the starting task
``dig_to_trees`` (doors on the map's edge rows), on layouts drawn anew. The room is one of the
curriculum generator's corner rooms (``obelisk.tasks.generate.CORNER_ROOMS``: four shapes, every
door); the agent and one or two killers stand on random open cells, and nothing else is on the map:
no zombie, angel, cow or pickable, so no benchmark family's combination and no benchmark map.
``curriculum.fresh_kind=fruit_rooms`` trains on them; ``scripts/unseen_rooms.py`` probes them.

``porous_rooms`` are the same rooms with each further wall cell diggable at even odds and two to four
killers, so that a near-random policy digs in often enough to learn from
(``curriculum.fresh_kind=porous_rooms``); the probe's rooms keep one door.

>>> tasks = fruit_rooms(3, torch.Generator().manual_seed(1))
>>> [t.name for t in tasks], {frozenset(t.elements()) for t in tasks} == {frozenset(ELEMENTS)}
(['room0', 'room1', 'room2'], True)
"""

import torch

from obelisk.env import cells as C
from obelisk.tasks.generate import CORNER_ROOMS
from obelisk.tasks.task import Task

ELEMENTS = ("agent", "stone", "diggable", "fruit_tree", "killer")
KILLERS = (1, 2)  # the fewest and most killers outside a fruit room
POROUS_KILLERS = (2, 4)  # the same, outside a porous room


def fruit_room(generator: torch.Generator, name: str, porous: bool = False) -> Task:
    """One map: a corner room of fruit trees behind a diggable door; the agent and 1-2 killers outside.
    ``porous``: each other wall cell is diggable too at even odds, and 2-4 killers stand outside."""
    corner = int(torch.randint(CORNER_ROOMS.shape[0], (1,), generator=generator))
    shape = int(torch.randint(CORNER_ROOMS.shape[1], (1,), generator=generator))
    wall, interior, door = CORNER_ROOMS[corner, shape]
    if porous:  # a setting of the whole draw, never a branch on one map's cells
        more = wall & (torch.rand(C.N_CELLS, generator=generator) < 0.5)
        wall, door = wall & ~more, door | more
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[interior], grid[door] = C.STONE, C.TREE, C.DIGGABLE
    open_cells = (~(wall | interior | door)).nonzero().squeeze(1)
    low, high = POROUS_KILLERS if porous else KILLERS
    n_killers = low + int(torch.randint(high - low + 1, (1,), generator=generator))
    cells = open_cells[torch.randperm(len(open_cells), generator=generator)[: 1 + n_killers]]
    grid[cells[0]], grid[cells[1:]] = C.AGENT, C.KILLER
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return Task(rows, name=name)


def fruit_rooms(n: int, generator: torch.Generator, prefix: str = "room", porous: bool = False) -> list[Task]:
    """``n`` distinct fruit rooms (``porous``: porous rooms) named ``f"{prefix}{i}"``; deterministic
    given ``generator``."""
    tasks, seen = [], set()
    while len(tasks) < n:
        task = fruit_room(generator, f"{prefix}{len(tasks)}", porous)
        if task.rows not in seen:
            seen.add(task.rows)
            tasks.append(task)
    return tasks


def porous_rooms(n: int, generator: torch.Generator, prefix: str = "room") -> list[Task]:
    """``n`` distinct porous rooms (``fruit_room(porous=True)``); deterministic given ``generator``.

    >>> rooms = porous_rooms(200, torch.Generator().manual_seed(0))
    >>> count = lambda task, code: sum(row.count(code) for row in task.rows)
    >>> min(count(t, C.DIGGABLE) for t in rooms), max(count(t, C.DIGGABLE) for t in rooms)
    (1, 7)
    >>> sorted({count(t, C.KILLER) for t in rooms})
    [2, 3, 4]
    """
    return fruit_rooms(n, generator, prefix, porous=True)

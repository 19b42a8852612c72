"""Fruit rooms: one walled room of fruit trees in a corner, its one door diggable, killers outside.

The trees are reached only by digging the door with a killer: the skill of the starting task
``dig_to_trees`` (doors on the map's edge rows), on layouts drawn anew. The room is one of the
curriculum generator's corner rooms (``obelisk.tasks.generate.CORNER_ROOMS``: four shapes, every
door); the agent and one or two killers stand on random open cells, and nothing else is on the map:
no zombie, angel, cow or pickable, so no benchmark family's combination and no benchmark map.
``curriculum.fresh_kind=fruit_rooms`` trains on them; ``scripts/unseen_rooms.py`` probes them.

Two other kinds (``ROOM_KINDS``) make digging in easier to find. ``porous`` rooms have each further
wall cell diggable at even odds and two to four killers outside (``curriculum.fresh_kind=porous_rooms``);
``doorstep`` rooms are porous rooms with the agent beside a door and its killers beside the agent
(``curriculum.fresh_kind=doorstep_rooms``). ``scripts/unseen_rooms.py`` measures how often random
actions dig in on each.

>>> tasks = fruit_rooms(3, torch.Generator().manual_seed(1))
>>> [t.name for t in tasks], {frozenset(t.elements()) for t in tasks} == {frozenset(ELEMENTS)}
(['room0', 'room1', 'room2'], True)
"""

import torch

from obelisk.env import cells as C
from obelisk.tasks.generate import CORNER_ROOMS
from obelisk.tasks.task import Task

ELEMENTS = ("agent", "stone", "diggable", "fruit_tree", "killer")
ROOM_KINDS = ("one_door", "porous", "doorstep")
KILLERS = {"one_door": (1, 2), "porous": (2, 4), "doorstep": (1, 3)}  # the fewest and most killers


def _beside(mask: torch.Tensor) -> torch.Tensor:
    """``[81]`` bool: the cells next to (not diagonal to) a cell of ``mask``."""
    m, out = mask.view(C.SIZE, C.SIZE), torch.zeros(C.SIZE, C.SIZE, dtype=torch.bool)
    out[1:] |= m[:-1]
    out[:-1] |= m[1:]
    out[:, 1:] |= m[:, :-1]
    out[:, :-1] |= m[:, 1:]
    return out.flatten()


def _pick(cells: torch.Tensor, k: int, generator: torch.Generator) -> torch.Tensor:
    """Up to ``k`` of the ``True`` cells of ``cells``, at random."""
    index = cells.nonzero().squeeze(1)
    return index[torch.randperm(len(index), generator=generator)[:k]]


def fruit_room(generator: torch.Generator, name: str, kind: str = "one_door") -> Task:
    """One map: a corner room of fruit trees behind a diggable door; the agent and 1-2 killers outside.

    ``kind="porous"``: each other wall cell is diggable too at even odds, and 2-4 killers stand
    outside. ``kind="doorstep"``: a porous room, with the agent on a cell beside a door and 1-3
    killers on the open cells beside the agent (as many as there are)."""
    corner = int(torch.randint(CORNER_ROOMS.shape[0], (1,), generator=generator))
    shape = int(torch.randint(CORNER_ROOMS.shape[1], (1,), generator=generator))
    wall, interior, door = CORNER_ROOMS[corner, shape]
    if kind != "one_door":  # a setting of the whole draw, never a branch on one map's cells
        more = wall & (torch.rand(C.N_CELLS, generator=generator) < 0.5)
        wall, door = wall & ~more, door | more
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[interior], grid[door] = C.STONE, C.TREE, C.DIGGABLE
    outside = ~(wall | interior | door)
    low, high = KILLERS[kind]
    n_killers = low + int(torch.randint(high - low + 1, (1,), generator=generator))
    if kind == "doorstep":
        agent = _pick(outside & _beside(door), 1, generator)
        grid[agent] = C.AGENT
        grid[_pick(outside & _beside(grid == C.AGENT), n_killers, generator)] = C.KILLER
    else:
        cells = _pick(outside, 1 + n_killers, generator)
        grid[cells[0]], grid[cells[1:]] = C.AGENT, C.KILLER
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return Task(rows, name=name)


def fruit_rooms(n: int, generator: torch.Generator, prefix: str = "room", kind: str = "one_door") -> list[Task]:
    """``n`` distinct fruit rooms of ``kind`` (``ROOM_KINDS``) named ``f"{prefix}{i}"``; deterministic
    given ``generator``.

    >>> rooms = fruit_rooms(200, torch.Generator().manual_seed(0), kind="porous")
    >>> count = lambda task, code: sum(row.count(code) for row in task.rows)
    >>> min(count(t, C.DIGGABLE) for t in rooms), max(count(t, C.DIGGABLE) for t in rooms)
    (1, 7)
    >>> sorted({count(t, C.KILLER) for t in rooms})
    [2, 3, 4]
    """
    if kind not in ROOM_KINDS:
        raise ValueError(f"room kind {kind!r} is unknown; choose from {', '.join(ROOM_KINDS)}")
    tasks, seen = [], set()
    while len(tasks) < n:
        task = fruit_room(generator, f"{prefix}{len(tasks)}", kind)
        if task.rows not in seen:
            seen.add(task.rows)
            tasks.append(task)
    return tasks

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
(``curriculum.fresh_kind=doorstep_rooms``). ``door_rows`` maps are not rooms but ``dig_to_trees`` drawn
anew: a whole row or column of doors with fruit trees behind it, on one side of the map or two
opposite ones, and the agent ringed by four to eight killers (``curriculum.fresh_kind=door_rows``).
``scripts/unseen_rooms.py`` measures how often random actions dig in on each.

``reach`` rooms have one door, like ``one_door`` rooms, and the agent one to three steps from the
doorstep, one or two killers beside it, as on the angels family's maps: ``scripts/unseen_orchards.py
--kind reach`` asks whether an agent digs in from a distance. ``obelisk.tasks.strips`` draws rooms
behind a wall across the map instead.

>>> tasks = fruit_rooms(3, torch.Generator().manual_seed(1))
>>> [t.name for t in tasks], {frozenset(t.elements()) for t in tasks} == {frozenset(ELEMENTS)}
(['room0', 'room1', 'room2'], True)
"""

import torch

from obelisk.env import cells as C
from obelisk.tasks.generate import CORNER_ROOMS
from obelisk.tasks.task import Task

ELEMENTS = ("agent", "stone", "diggable", "fruit_tree", "killer")
ROOM_KINDS = ("one_door", "porous", "doorstep", "door_rows", "reach")
# The fewest and most killers on a map of each kind.
KILLERS = {"one_door": (1, 2), "porous": (2, 4), "doorstep": (1, 3), "door_rows": (4, 8), "reach": (1, 2)}
REACH = 3  # a reach room's agent stands 1 to REACH steps from the doorstep


def beside(mask: torch.Tensor) -> torch.Tensor:
    """``[81]`` bool: the cells next to (not diagonal to) a cell of ``mask``."""
    m, out = mask.view(C.SIZE, C.SIZE), torch.zeros(C.SIZE, C.SIZE, dtype=torch.bool)
    out[1:] |= m[:-1]
    out[:-1] |= m[1:]
    out[:, 1:] |= m[:, :-1]
    out[:, :-1] |= m[:, 1:]
    return out.flatten()


def pick(cells: torch.Tensor, k: int, generator: torch.Generator) -> torch.Tensor:
    """Up to ``k`` of the ``True`` cells of ``cells``, at random."""
    index = cells.nonzero().squeeze(1)
    return index[torch.randperm(len(index), generator=generator)[:k]]


def fruit_room(generator: torch.Generator, name: str, kind: str = "one_door") -> Task:
    """One map: a corner room of fruit trees behind a diggable door; the agent and 1-2 killers outside.

    ``kind="porous"``: each other wall cell is diggable too at even odds, and 2-4 killers stand
    outside. ``kind="doorstep"``: a porous room, with the agent on a cell beside a door and 1-3
    killers on the open cells beside the agent (as many as there are). ``kind="reach"``: a room
    with one door, the agent 1 to ``REACH`` steps (on open cells) from the cells beside it, 1-2
    killers beside the agent."""
    corner = int(torch.randint(CORNER_ROOMS.shape[0], (1,), generator=generator))
    shape = int(torch.randint(CORNER_ROOMS.shape[1], (1,), generator=generator))
    wall, interior, door = CORNER_ROOMS[corner, shape]
    if kind not in ("one_door", "reach"):  # a setting of the whole draw, never a branch on one map's cells
        more = wall & (torch.rand(C.N_CELLS, generator=generator) < 0.5)
        wall, door = wall & ~more, door | more
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[interior], grid[door] = C.STONE, C.TREE, C.DIGGABLE
    outside = ~(wall | interior | door)
    low, high = KILLERS[kind]
    n_killers = low + int(torch.randint(high - low + 1, (1,), generator=generator))
    if kind in ("doorstep", "reach"):  # the agent near a door, its killers beside it
        start = steps_from_doorstep(outside, door, generator) if kind == "reach" else outside & beside(door)
        grid[pick(start, 1, generator)] = C.AGENT
        grid[pick(outside & beside(grid == C.AGENT), n_killers, generator)] = C.KILLER
    else:
        cells = pick(outside, 1 + n_killers, generator)
        grid[cells[0]], grid[cells[1:]] = C.AGENT, C.KILLER
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return Task(rows, name=name)


def steps_from_doorstep(outside: torch.Tensor, door: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """``[81]`` bool: the open cells a drawn 1 to ``REACH`` steps from the cells beside a door (fewer
    where the map has no cell so far), walking on open cells only."""
    rings, seen = [outside & beside(door)], outside & beside(door)
    for _ in range(REACH):
        rings.append(outside & beside(rings[-1]) & ~seen)
        seen = seen | rings[-1]
    steps = 1 + _draw(generator, REACH)
    while not rings[steps].any():
        steps -= 1
    return rings[steps]


def _draw(generator: torch.Generator, high: int) -> int:
    """An integer in ``[0, high)``."""
    return int(torch.randint(high, (1,), generator=generator))


def door_rows(generator: torch.Generator, name: str) -> Task:
    """One ``dig_to_trees`` drawn anew: 1-2 rows of fruit trees behind a row of doors, at the top
    and, at even odds, the bottom too; the agent on an open row at least two from each door row,
    4-8 killers on the open cells within two of it; then the whole map transposed at even odds.

    >>> task = door_rows(torch.Generator().manual_seed(0), "rows0")
    >>> count = lambda code: sum(row.count(code) for row in task.rows)
    >>> count(C.DIGGABLE) in (C.SIZE, 2 * C.SIZE), 4 <= count(C.KILLER) <= 8, count(C.AGENT)
    (True, True, 1)
    """
    grid = torch.zeros(C.SIZE, C.SIZE, dtype=torch.uint8)
    top, bottom = 1 + _draw(generator, 2), _draw(generator, 2) * (1 + _draw(generator, 2))
    grid[:top], grid[top] = C.TREE, C.DIGGABLE
    if bottom:
        grid[C.SIZE - bottom :], grid[C.SIZE - 1 - bottom] = C.TREE, C.DIGGABLE
    rows = torch.arange(C.SIZE).view(-1, 1).expand(C.SIZE, C.SIZE)
    last_row = C.SIZE - 1 - (bottom + 2 if bottom else 0)
    open_rows = (rows >= top + 2) & (rows <= last_row)
    agent = pick(open_rows.flatten(), 1, generator)
    grid.view(-1)[agent] = C.AGENT
    row, col = divmod(int(agent), C.SIZE)
    cols = rows.t()
    near = ((rows - row).abs() <= 2) & ((cols - col).abs() <= 2) & (grid == C.EMPTY)
    low, high = KILLERS["door_rows"]
    grid.view(-1)[pick(near.flatten(), low + _draw(generator, high - low + 1), generator)] = C.KILLER
    if _draw(generator, 2):
        grid = grid.t()
    return Task(tuple(tuple(int(v) for v in r) for r in grid), name=name)


def fruit_rooms(n: int, generator: torch.Generator, prefix: str = "room", kind: str = "one_door") -> list[Task]:
    """``n`` distinct fruit rooms (or door-row maps) of ``kind`` (``ROOM_KINDS``) named ``f"{prefix}{i}"``;
    deterministic given ``generator``.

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
        name = f"{prefix}{len(tasks)}"
        task = door_rows(generator, name) if kind == "door_rows" else fruit_room(generator, name, kind)
        if task.rows not in seen:
            seen.add(task.rows)
            tasks.append(task)
    return tasks

"""Strip rooms: a stone wall across the whole map, rooms behind it side by side, one of them fruit.

The angels family's maps (``obelisk.tasks.families.angels``) put their rooms in a row behind a wall that
spans the map, each with one diggable door, the agent and its killer in the open. Agents that dig into
corner rooms (``obelisk.tasks.rooms``) from as far seldom dig there, even with fruit trees standing for
the angels and no zombie (``scripts/fruit_for_angels.py``, on the validation split;
``docs/results.md``). ``strip_room`` draws such walls on maps of their own: one to three rows behind a
wall along an edge, split into one to three rooms by stone columns, each room with one diggable door;
one room full of fruit trees, the others empty; the agent one to three steps from a door's doorstep
(``start="reach"``) or on the fruit room's doorstep itself (``start="doorstep"``, as on
``obelisk.tasks.rooms``' doorstep rooms), one or two killers beside it; then one of the 8 symmetries of
the square. ``porous=True`` makes the fruit room's front diggable cell by cell at even odds, as
``obelisk.tasks.rooms``' porous rooms, the rest of the wall stone. A draw whose walls are a benchmark
layout's or the paper's test map's, in any symmetry, is drawn again, so no strip room is a benchmark map
with its elements swapped. Agent, stone, diggable, killer and fruit tree only: ``dig_to_trees``'s
elements, no family's combination.

>>> room = strip_room(torch.Generator().manual_seed(0), "strip0")
>>> sorted(room.elements())
['agent', 'diggable', 'fruit_tree', 'killer', 'stone']
>>> walls(room.rows) in benchmark_walls()
False
"""

from functools import cache

import torch

from obelisk.env import cells as C
from obelisk.tasks.families.family import paper_test_layout
from obelisk.tasks.families.maps import symmetry
from obelisk.tasks.families.suite import FAMILIES
from obelisk.tasks.rooms import beside, pick, steps_from_doorstep
from obelisk.tasks.task import Task

DEPTH, ROOMS, KILLERS = (1, 3), (1, 3), (1, 2)  # the fewest and most rows behind the wall, rooms, killers
STARTS = ("reach", "doorstep")  # the agent 1 to 3 steps from a doorstep, or on the fruit room's
WALLS = {C.STONE: "#", C.DIGGABLE: "D", C.PICKABLE: "P"}


def walls(rows) -> tuple[str, ...]:
    """A map's walls alone: its stone, diggable and pickable cells, every other cell ``.``."""
    return tuple("".join(WALLS.get(v, ".") for v in row) for row in rows)


@cache
def benchmark_walls() -> frozenset:
    """The walls of every benchmark layout (both splits of every family) and of the paper's test map,
    in all 8 symmetries."""
    layouts = [paper_test_layout()] + [
        layout
        for family in FAMILIES.values()
        for split in ("validation", "test")
        for layout in family.layouts_of(split)
    ]
    found = set()
    for layout in layouts:
        rows = tuple("".join(ch if ch in "#DP" else "." for ch in line) for line in layout.lines())
        found |= {symmetry(rows, s) for s in range(8)}
    return frozenset(found)


def _between(low_high: tuple[int, int], generator: torch.Generator) -> int:
    low, high = low_high
    return low + int(torch.randint(high - low + 1, (1,), generator=generator))


def _draw(generator: torch.Generator, start: str, porous: bool) -> torch.Tensor:
    """One strip map along the top edge, as a ``[9, 9]`` grid, before its symmetry."""
    grid = torch.zeros(C.SIZE, C.SIZE, dtype=torch.uint8)
    depth, n_rooms = _between(DEPTH, generator), _between(ROOMS, generator)
    grid[depth] = C.STONE
    cuts = sorted((1 + torch.randperm(C.SIZE - 2, generator=generator)[: n_rooms - 1]).tolist())
    for cut in cuts:
        grid[:depth, cut] = C.STONE
    spans = [(lo, hi) for lo, hi in zip([0] + [c + 1 for c in cuts], cuts + [C.SIZE]) if hi > lo]
    fruit = int(torch.randint(len(spans), (1,), generator=generator))
    fruit_door = torch.zeros(C.SIZE, C.SIZE, dtype=torch.bool)
    for k, (lo, hi) in enumerate(spans):
        column = lo + int(torch.randint(hi - lo, (1,), generator=generator))
        grid[depth, column] = C.DIGGABLE
        if k == fruit:
            grid[:depth, lo:hi] = C.TREE
            fruit_door[depth, column] = True
    if porous:  # the fruit room's front diggable cell by cell at even odds, as obelisk.tasks.rooms' porous rooms
        lo, hi = spans[fruit]
        front = grid[depth, lo:hi]
        front[(torch.rand(hi - lo, generator=generator) < 0.5) & (front == C.STONE)] = C.DIGGABLE
        fruit_door[depth, lo:hi] = front == C.DIGGABLE
    flat, door = grid.view(-1), (grid == C.DIGGABLE).view(-1)
    outside = torch.zeros(C.SIZE, C.SIZE, dtype=torch.bool)
    outside[depth + 1 :] = True
    outside = outside.view(-1)
    if start == "doorstep":
        cells = outside & beside(fruit_door.view(-1))
    else:
        cells = steps_from_doorstep(outside, door, generator)
    flat[pick(cells, 1, generator)] = C.AGENT
    killers = _between(KILLERS, generator)
    flat[pick(outside & beside(flat == C.AGENT) & (flat == C.EMPTY), killers, generator)] = C.KILLER
    return grid


def strip_room(generator: torch.Generator, name: str, start: str = "reach", porous: bool = False) -> Task:
    """One strip-room map (see the module), the agent placed by ``start`` (``STARTS``); ``porous``: the fruit
    room's front is diggable cell by cell at even odds, not through one door. Deterministic given
    ``generator``."""
    if start not in STARTS:
        raise ValueError(f"strip room start={start!r} is unknown; choose from {', '.join(STARTS)}")
    while True:
        grid = tuple(tuple(int(v) for v in row) for row in _draw(generator, start, porous))
        rows = symmetry(grid, int(torch.randint(8, (1,), generator=generator)))
        if walls(rows) not in benchmark_walls():
            return Task(rows, name=name)


def strip_rooms(
    n: int, generator: torch.Generator, prefix: str = "strip", start: str = "reach", porous: bool = False
) -> list[Task]:
    """``n`` distinct strip rooms named ``f"{prefix}{i}"``, drawn by ``strip_room``'s ``start`` and
    ``porous``; deterministic given ``generator``.

    >>> rooms = strip_rooms(100, torch.Generator().manual_seed(1))
    >>> sorted({sum(row.count(C.DIGGABLE) for row in t.rows) for t in rooms})
    [1, 2, 3]
    """
    tasks, seen = [], set()
    while len(tasks) < n:
        task = strip_room(generator, f"{prefix}{len(tasks)}", start, porous)
        if task.rows not in seen:
            seen.add(task.rows)
            tasks.append(task)
    return tasks

"""Fruit maps of their own, each with a poison look-alike (``<name>_poison``, ``Task.fruit_scale=-1``).

On ``fruit_trees`` and its twin the agent learns to taste in imagination and then eat or abstain, but
on fruit maps it never trained on it does not (``scripts/lookalike_transfer.py``). These three
layouts (``experiment=research/twins_orchards``) ask whether the use becomes a skill when it pays on
several maps. Fruit trees and stone only; none is built from a test, benchmark or probe map
(``tests/test_research_recipes.py``).

``orchard_twins`` draws such maps anew, each one fruit or poison at even odds, so that on them only an
imagined taste says whether to eat (``curriculum.fresh_kind=orchard_twins``). ``room_twin`` does the
same for a fruit room of ``obelisk.tasks.rooms``, whose trees are reached only by digging in, so that
the taste is had only by acting through a door; ``orchard_room_twins`` draws half of each
(``curriculum.fresh_kind=orchard_room_twins``). ``strip_room_twins`` draws every slot a strip room of
``obelisk.tasks.strips`` so twinned (``curriculum.fresh_kind=strip_room_twins``): rooms behind a wall
across the map, as on the angels family's maps, and nothing else in the pool.
``curriculum.fresh_kind=orchard_doorstep_strip_twins`` draws half orchards and half strip rooms whose
agent stands on the fruit room's doorstep, as ``orchard_room_twins`` does with corner rooms;
``orchard_porous_strip_twins`` the same with the fruit room's front diggable cell by cell at even odds.

>>> twins = orchard_twins(4, torch.Generator().manual_seed(0))
>>> [t.name for t in twins], sorted({t.fruit_scale for t in twins})
(['orchard0', 'orchard1', 'orchard2', 'orchard3'], [-1.0, 1.0])
>>> mixed = orchard_room_twins(4, torch.Generator().manual_seed(0))
>>> [t.name for t in mixed], [any(C.DIGGABLE in row for row in t.rows) for t in mixed]
(['orchard0', 'orchard1', 'room2', 'room3'], [False, False, True, True])
>>> strips = strip_room_twins(40, torch.Generator().manual_seed(0))
>>> strips[0].name, sorted({t.fruit_scale for t in strips}), all(C.DIGGABLE in sum(t.rows, ()) for t in strips)
('room0', [-1.0, 1.0], True)
"""

from dataclasses import replace

import torch

from obelisk.env import cells as C
from obelisk.tasks.rooms import fruit_room
from obelisk.tasks.strips import strip_room
from obelisk.tasks.task import Task

TREES = (2, 8)  # the fewest and most fruit trees on a drawn orchard
STONES = (0, 6)  # the fewest and most stone cells

ORCHARD_ASCII = {
    # A diagonal of trees through the corners, the agent in the middle.
    "orchard_diagonal": """
        T........
        .T.......
        ..T......
        .........
        ....@....
        .........
        ......T..
        .......T.
        ........T
    """,
    # Trees at the ends of two stone lanes, open at both sides.
    "orchard_lanes": """
        .........
        .#######.
        .T.....T.
        .#######.
        ....@....
        .#######.
        .T.....T.
        .#######.
        .........
    """,
    # A row of trees along the far edge.
    "orchard_far": """
        ....@....
        .........
        .........
        .........
        .........
        .........
        .........
        .........
        T.T.T.T.T
    """,
}


def orchard_twin(generator: torch.Generator, name: str) -> Task:
    """One open map of 2-8 fruit trees and 0-6 stones on random cells, the agent on another; its fruit
    pays 1 or, at even odds, costs 1 (``Task.fruit_scale``), which nothing on the map shows."""
    n_trees = int(torch.randint(TREES[0], TREES[1] + 1, (1,), generator=generator))
    n_stones = int(torch.randint(STONES[0], STONES[1] + 1, (1,), generator=generator))
    cells = torch.randperm(C.N_CELLS, generator=generator)[: 1 + n_trees + n_stones]
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[cells[0]], grid[cells[1 : 1 + n_trees]], grid[cells[1 + n_trees :]] = C.AGENT, C.TREE, C.STONE
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return _fruit_or_poison(Task(rows, name=name), generator)


def _fruit_or_poison(task: Task, generator: torch.Generator, p_poison: float = 0.5) -> Task:
    """``task`` with its fruit paying 1 or, with probability ``p_poison``, costing 1."""
    poison = bool(torch.rand((), generator=generator) < p_poison)
    return replace(task, fruit_scale=-1.0 if poison else 1.0)


# Room kinds of obelisk.tasks.strips: the agent's start, and whether the fruit room's front is porous.
STRIP_KINDS = {"strip": ("reach", False), "doorstep_strip": ("doorstep", False), "porous_strip": ("doorstep", True)}


def room_twin(generator: torch.Generator, name: str, kind: str = "doorstep", p_poison: float = 0.5) -> Task:
    """One fruit room of ``kind`` (``obelisk.tasks.rooms.ROOM_KINDS``, or ``STRIP_KINDS``' strip rooms of
    ``obelisk.tasks.strips``), its fruit a poison with probability ``p_poison``."""
    if kind in STRIP_KINDS:
        room = strip_room(generator, name, *STRIP_KINDS[kind])
    else:
        room = fruit_room(generator, name, kind)
    return _fruit_or_poison(room, generator, p_poison)


def orchard_twins(n: int, generator: torch.Generator, prefix: str = "orchard") -> list[Task]:
    """``n`` drawn orchards named ``f"{prefix}{i}"``; deterministic given ``generator``."""
    return [orchard_twin(generator, f"{prefix}{i}") for i in range(n)]


def orchard_room_twins(
    n: int, generator: torch.Generator, room_poison: float = 0.5, room_kind: str = "doorstep"
) -> list[Task]:
    """``n`` drawn twins: the first half orchards (``orchard<i>``, fruit or poison at even odds), the rest
    rooms of ``room_kind`` (``room<i>``, doorstep rooms by default), each a poison with probability
    ``room_poison``."""
    half = n // 2
    orchards = orchard_twins(half, generator)
    return orchards + [room_twin(generator, f"room{i}", room_kind, room_poison) for i in range(half, n)]


def strip_room_twins(n: int, generator: torch.Generator, room_poison: float = 0.5) -> list[Task]:
    """``n`` strip rooms (``room<i>``, ``obelisk.tasks.strips``), each a poison with probability ``room_poison``."""
    return [room_twin(generator, f"room{i}", "strip", room_poison) for i in range(n)]

"""Random training tasks, in the spirit of the paper's Figure 1 (right), built as one batch of tensors.

Each task first draws which elements it may hold (each with probability ``p_element``)
and whether it has rooms (``p_rooms``; rooms bring stone and diggable). A draw holding
every withheld element then loses one of them, picked at random: no task can hold the
withheld combination, and nothing is ever rejected and redrawn. ``withheld`` may also be
a list of combinations (the benchmark's families,
``obelisk.tasks.families.suite.withheld_combinations``): each is broken in turn, and
dropping an element never completes an earlier one. A task whose rooms kept their stone
and diggable gets one or two rooms (stone walls, one diggable door, in distinct corners)
with a random mix of the drawn elements inside; the agent and the rest of the drawn
elements go on random cells of the open space. A drawn element may end up absent (a
count of 0), never the reverse. All of it is vectorised over the batch: 100 tasks take a
few milliseconds, 100,000 about a second.

>>> g = torch.Generator().manual_seed(0)
>>> tasks = random_tasks(100, g)
>>> len(tasks), sum(t.to_ascii().count("@") for t in tasks)
(100, 100)
>>> any(t.contains_all(DEFAULT_WITHHELD) for t in tasks)
False
"""

from collections.abc import Sequence

import torch

from obelisk.env import cells as C
from obelisk.env.gridworld import as_combinations
from obelisk.tasks.task import Task

DEFAULT_WITHHELD = ("zombie", "angel", "killer")

# What a task may hold besides the agent, as ``Task.elements()`` names them.
ELEMENTS = ("zombie", "cow", "angel", "stone", "diggable", "pickable", "killer", "fruit_tree", "empty_tree")
KINDS = ("agent",) + ELEMENTS  # what gets placed: the agent once, in the open, never in a room
# (fewest, most) of each drawn element in the open space and, all rooms together,
# inside the rooms. Stone and diggable may be 0 in the open: rooms already show them.
OPEN_COUNTS = {
    "agent": (1, 1),
    "zombie": (1, 4),
    "cow": (1, 3),
    "angel": (1, 3),
    "stone": (0, 6),
    "diggable": (0, 3),
    "pickable": (1, 4),
    "killer": (1, 2),
    "fruit_tree": (1, 3),
    "empty_tree": (1, 2),
}
ROOM_COUNTS = {
    "agent": (0, 0),
    "zombie": (0, 1),
    "cow": (0, 2),
    "angel": (0, 4),
    "stone": (0, 0),
    "diggable": (0, 0),
    "pickable": (0, 2),
    "killer": (0, 1),
    "fruit_tree": (0, 3),
    "empty_tree": (0, 1),
}
ROOM_SHAPES = ((2, 2), (2, 3), (3, 2), (3, 3))  # interior (rows, columns), walls add one of each


def _top_left_rooms() -> torch.Tensor:
    """``[T, 3, 9, 9]`` bool (wall, interior, door) of every top-left room: each shape, each door."""
    rooms = []
    for height, width in ROOM_SHAPES:
        doors = [(height, c) for c in range(width)] + [(r, width) for r in range(height)]
        for door in doors:
            room = torch.zeros(3, C.SIZE, C.SIZE, dtype=torch.bool)
            room[0, height, : width + 1] = True  # the grid's edge closes the other two sides
            room[0, : height + 1, width] = True
            room[1, :height, :width] = True
            room[0][door], room[2][door] = False, True
            rooms.append(room)
    return torch.stack(rooms)


def _corner_rooms() -> torch.Tensor:
    """``[4, T, 3, 81]``: the top-left rooms mirrored into each corner (at most 4x4, so never overlapping)."""
    top_left = _top_left_rooms()
    corners = [top_left, top_left.flip(-1), top_left.flip(-2), top_left.flip(-1, -2)]
    return torch.stack(corners).flatten(-2)


CORNER_ROOMS = _corner_rooms()


def draw_elements(
    n: int, generator: torch.Generator, withheld, p_element: float = 0.5, p_rooms: float = 0.5
) -> tuple[torch.Tensor, torch.Tensor]:
    """Which elements each task may hold, ``[n, len(ELEMENTS)]`` bool, never all of ``withheld``
    (one combination, or each of a list of them); and ``[n]`` bool: does it get rooms (then it
    holds stone and diggable)."""
    combos = as_combinations(withheld)
    unknown = {name for combo in combos for name in combo} - set(ELEMENTS)
    if unknown:
        raise ValueError(f"withheld elements {sorted(unknown)} are not among {ELEMENTS}")
    present = torch.rand(n, len(ELEMENTS), generator=generator) < p_element
    rooms = torch.rand(n, generator=generator) < p_rooms
    stone, diggable = ELEMENTS.index("stone"), ELEMENTS.index("diggable")
    present[:, stone] |= rooms
    present[:, diggable] |= rooms
    for combo in combos:  # after the rooms' stone and diggable, so that nothing re-adds a dropped one
        columns = torch.tensor([ELEMENTS.index(name) for name in combo])
        full = present[:, columns].all(1)
        dropped = columns[torch.randint(len(columns), (n,), generator=generator)]
        present[full.nonzero().squeeze(1), dropped[full]] = False
    return present, rooms & present[:, stone] & present[:, diggable]


def _draw_counts(present: torch.Tensor, counts: dict, generator: torch.Generator) -> torch.Tensor:
    """``[n, K]`` int64: how many of each drawn element (0 for those not drawn)."""
    low = torch.tensor([counts[name][0] for name in KINDS])
    high = torch.tensor([counts[name][1] for name in KINDS])
    draw = torch.rand(present.shape, generator=generator)
    return (low + (draw * (high - low + 1)).long().clamp(max=high - low)) * present


def _draw_rooms(with_rooms: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """``[n, 3, 81]`` bool wall, interior and door cells: 1 or 2 rooms (in distinct corners)
    where ``with_rooms``, none elsewhere."""
    n = with_rooms.shape[0]
    n_rooms = with_rooms.long() * (1 + (torch.rand(n, generator=generator) < 0.5).long())
    corners = torch.rand(n, 4, generator=generator).argsort(dim=1)[:, :2]
    shapes = torch.randint(CORNER_ROOMS.shape[1], (n, 2), generator=generator)
    rooms = torch.zeros(n, 3, C.N_CELLS, dtype=torch.bool)
    for slot in range(2):
        built = (n_rooms > slot).view(n, 1, 1)
        rooms |= CORNER_ROOMS[corners[:, slot], shapes[:, slot]] & built
    return rooms


def _place(
    grid: torch.Tensor,
    areas: list[torch.Tensor],
    counts: list[torch.Tensor],
    codes: torch.Tensor,
    generator: torch.Generator,
) -> torch.Tensor:
    """Fill disjoint ``areas[a]`` with ``counts[a][:, k]`` cells of ``codes[k]`` each, on random cells.

    One sort serves every area: cells get random keys in ``[a, a + 1)`` for area ``a``
    (above all areas elsewhere), so in each task's order the areas come one after
    another, and the cell of rank r gets the kind whose slice of the counts holds r.
    Each area's slices end with a "nothing" slice up to the area's size: what does not
    fit is dropped, and unfilled cells keep their code.
    """
    n, nothing = grid.shape[0], 255
    keys = torch.full((n, C.N_CELLS), float(len(areas)) + 1)
    ends, start = [], torch.zeros(n, 1, dtype=torch.int32)
    for a, (area, count) in enumerate(zip(areas, counts)):
        keys = torch.where(area, torch.rand(n, C.N_CELLS, generator=generator) + a, keys)
        stop = start + area.sum(1, keepdim=True, dtype=torch.int32)
        ends += [(start + count.cumsum(1, dtype=torch.int32)).minimum(stop), stop]
        start = stop
    order = keys.argsort(dim=1, stable=True)
    rank = torch.empty(n, C.N_CELLS, dtype=torch.int32).scatter_(
        1, order, torch.arange(C.N_CELLS, dtype=torch.int32).expand(n, -1)
    )
    kind = torch.searchsorted(torch.cat(ends, 1), rank, right=True, out_int32=True)
    with_nothing = torch.cat([codes, torch.tensor([nothing], dtype=torch.uint8)])
    kind_codes = torch.cat([with_nothing.repeat(len(areas)), with_nothing[-1:]])
    placed = kind_codes[kind.long()]
    return torch.where(placed != nothing, placed, grid)


def random_grids(
    n: int,
    generator: torch.Generator,
    withheld: Sequence = DEFAULT_WITHHELD,
    p_element: float = 0.5,
    p_rooms: float = 0.5,
) -> torch.Tensor:
    """``[n, 9, 9]`` uint8 cell codes of ``n`` random tasks (see the module docstring)."""
    withheld = as_combinations(withheld)
    present, with_rooms = draw_elements(n, generator, withheld, p_element, p_rooms)
    rooms = _draw_rooms(with_rooms, generator)
    wall, interior, door = rooms.unbind(1)
    grid = torch.zeros(n, C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[door] = C.STONE, C.DIGGABLE
    present = torch.cat([torch.ones(n, 1, dtype=torch.bool), present], 1)  # as KINDS: the agent first
    room_counts = _draw_counts(present, ROOM_COUNTS, generator)
    open_counts = _draw_counts(present, OPEN_COUNTS, generator)
    codes = torch.tensor([C.CODE_OF[name] for name in KINDS], dtype=torch.uint8)
    grid = _place(grid, [interior, ~rooms.any(1)], [room_counts, open_counts], codes, generator)
    _assert_not_withheld(grid, withheld)
    return grid.view(n, C.SIZE, C.SIZE)


def _assert_not_withheld(grid: torch.Tensor, combos: list[tuple]) -> None:
    """Cheap guard: the construction above already makes this impossible."""
    for combo in combos:
        codes = torch.tensor([C.CODE_OF[name] for name in combo], dtype=torch.uint8)
        holds_all = (grid.unsqueeze(-1) == codes).any(1).all(1)
        if holds_all.any():
            raise RuntimeError(f"generated {int(holds_all.sum())} tasks holding {'+'.join(combo)}")


def random_tasks(
    n: int,
    generator: torch.Generator,
    withheld: Sequence = DEFAULT_WITHHELD,
    p_element: float = 0.5,
    p_rooms: float = 0.5,
    prefix: str = "random",
) -> list[Task]:
    """``n`` random training tasks named ``f"{prefix}{i}"``; deterministic given ``generator``."""
    cells = random_grids(n, generator, withheld, p_element, p_rooms).numpy().tobytes()
    rows = zip(*[iter(cells)] * C.SIZE)  # bytes to tuples of 9 ints, in C: 10x faster than tolist()
    grids = zip(*[rows] * C.SIZE)
    return [Task(grid, name=f"{prefix}{i}") for i, grid in enumerate(grids)]

"""What a benchmark family declares, and the map helpers its plans are built with.

A family is defined by a withheld combination of elements: every map of it holds them all,
and its intended solution uses each of them (the paper's appendix "Novelty and Thinking").
It declares its base layouts (the first ``n_validation`` give the validation split, the
others the test split), its scripted plans (``obelisk.tasks.families.plans``: the intended one and
the alternatives that the intended one must beat by ``margin`` on every map), its "solved"
predicate on the final world, and the key event of its causal test.

>>> rows = Task.from_ascii(TEST_TASK_ASCII).rows
>>> [divmod(d, 9) for d in room(rows, C.ANGEL)[1]], cells_of(rows, C.KILLER)
([(2, 3)], [49])
"""

from collections import deque
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import torch

from obelisk.tasks.families.maps import BenchmarkMap, Layout, draw_maps
from obelisk.tasks.families.plans import Phase, Rows, after, drop_phase, feasible, neighbours
from obelisk.env import cells as C
from obelisk.env.rules import World
from obelisk.tasks.task import TEST_TASK_ASCII, Task

SPLITS = ("validation", "test")
ROOM_WALLS = (C.STONE, C.DIGGABLE, C.PICKABLE)
DOORS = (C.DIGGABLE, C.PICKABLE)


@dataclass(frozen=True)
class Family:
    """A held-out family of maps; see the module docstring."""

    name: str
    withheld: tuple
    description: str
    layouts: tuple
    n_validation: int
    plans: Callable  # rows -> {plan name: Plan}, the intended plan among them
    intended: str
    margin: float  # the intended plan's mean trial reward beats every alternative's by this
    marks: Callable  # rows -> [9, 9] bool key cells, handed to ``solved``
    solved: Callable  # (final World, [B, 9, 9] marks) -> [B] bool
    key_event: str  # a field of ``obelisk.env.rules.Rewards``
    causal: tuple  # the key event's reward inside the imagination: true value, 0, negative
    variants: int = 4  # random fillings per layout
    equivalents: tuple = ()  # the same combination in another guise, withheld too (an empty tree fruits)
    # Layouts kept in a split although a scripted alternative beats the intended plan on them
    # (the paper's test map); the plan test asserts that this is still so.
    contested: tuple = ()

    def layouts_of(self, split: str) -> tuple:
        if split not in SPLITS:
            raise ValueError(f"split {split!r} is unknown; choose from {', '.join(SPLITS)}")
        return self.layouts[: self.n_validation] if split == "validation" else self.layouts[self.n_validation :]

    def split(self, split: str, seed: int = 0) -> list[BenchmarkMap]:
        """Every map of ``split``: each layout's fillings, each in its 8 symmetries."""
        return draw_maps(self.name, self.layouts_of(split), self.variants, seed, self.valid)

    def valid(self, rows) -> bool:
        """Does the map build its plans, and can the intended one be walked?"""
        try:
            return feasible(rows, self.plans(rows)[self.intended])
        except (ValueError, IndexError, StopIteration):
            return False


def cells_of(rows: Rows, code: int) -> list[int]:
    """In-env cells (row * 9 + col) holding ``code``, in reading order."""
    return [i for i in range(C.N_CELLS) if rows[i // C.SIZE][i % C.SIZE] == code]


def room(rows: Rows, code: int) -> tuple[set, list]:
    """The region around the first cell holding ``code`` (flood fill through all but stone,
    diggable and pickable cells) and the diggable or pickable doors in its walls."""
    start = cells_of(rows, code)[:1]
    seen, queue, doors = set(start), deque(start), set()
    while queue:
        here = queue.popleft()
        for _, nxt in neighbours(here):
            what = rows[nxt // C.SIZE][nxt % C.SIZE]
            if what in DOORS:
                doors.add(nxt)
            elif what not in ROOM_WALLS and nxt not in seen:
                seen.add(nxt)
                queue.append(nxt)
    return seen, sorted(doors)


def mask(cells: Iterable[int]) -> torch.Tensor:
    """``[9, 9]`` bool, True on ``cells``."""
    out = torch.zeros(C.N_CELLS, dtype=torch.bool)
    out[list(cells)] = True
    return out.view(C.SIZE, C.SIZE)


def pick_then_drop(rows: Rows, block: int, target: int) -> tuple:
    """Phases: walk onto ``block`` (picking it), then drop it onto ``target``."""
    pick = Phase(frozenset({block}))
    return pick, drop_phase(after(rows, [pick])[0], target)


def door_dug(world: World, marks: torch.Tensor) -> torch.Tensor:
    """``[B]`` bool: is some marked cell no longer diggable (the door was dug)?"""
    return (marks & (world.grid != C.DIGGABLE)).flatten(1).any(1)


def count(grid: torch.Tensor, code: int) -> torch.Tensor:
    """``[B]`` int64: cells holding ``code`` in each env."""
    return (grid == code).flatten(1).sum(1)


def paper_test_layout() -> Layout:
    """The paper's test map, as a fixed layout."""
    return Layout("paper_test_map", TEST_TASK_ASCII, fixed=True)


def task_of(rows: Rows) -> Task:
    return Task(tuple(tuple(row) for row in rows))

"""Benchmark maps: layouts with zones, random fillings, the 8 symmetries of the square, splits.

A ``Layout`` is a 9-line template. Its fixed cells use the symbols of ``obelisk.tasks.task``
(``#`` stone, ``D`` diggable, ``T`` fruit tree, ...); a lowercase letter (not ``t``) marks a
zone, filled at random: ``zones[letter] = (symbol, fewest, most)`` puts between ``fewest`` and
``most`` of ``symbol`` on distinct cells of the zone; the zone's other cells stay empty.
A layout may instead be one fixed map (``fixed=True``), drawn as it is.

Every drawn map is then shown in all 8 symmetries of the square (the dihedral group D4:
4 rotations, each also mirrored left-right). Draws are deterministic under a seed.

>>> layout = Layout("demo", "\\n".join(["s........"] + ["zzzzzzzzz"] * 8),
...                 {"s": ("@", 1, 1), "z": ("Z", 2, 3)})
>>> draw = layout.draw("seed")
>>> draw.count("@"), 2 <= draw.count("Z") <= 3
(1, True)
>>> [symmetry(("ab", "cd"), s) for s in (0, 1, 4)]
[('ab', 'cd'), ('ca', 'db'), ('ba', 'dc')]
"""

import random
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from obelisk.env import cells as C
from obelisk.tasks.task import SYMBOLS, Task

N_SYMMETRIES = 8
SYMMETRY_NAMES = ("id", "rot90", "rot180", "rot270", "flip", "flip_rot90", "flip_rot180", "flip_rot270")


@dataclass(frozen=True)
class Layout:
    """A base layout of a family: a template and how its zones are filled."""

    name: str
    template: str
    zones: dict = field(default_factory=dict)  # letter -> (symbol, fewest, most)
    fixed: bool = False  # the template is a whole map, drawn as it is (the paper's test map)

    def lines(self) -> list[str]:
        lines = [line.strip() for line in self.template.strip("\n").splitlines() if line.strip()]
        if len(lines) != C.SIZE or any(len(line) != C.SIZE for line in lines):
            raise ValueError(f"layout {self.name!r} is not 9 lines of 9 cells")
        return lines

    def draw(self, seed: str) -> str:
        """One filling of the zones as a 9-line ASCII map; ``seed`` (any string) fixes it."""
        lines = self.lines()
        if self.fixed:
            return "\n".join(lines) + "\n"
        rng, cells = random.Random(seed), [list(line) for line in lines]
        for letter in sorted(self.zones):
            symbol, low, high = self.zones[letter]
            zone = [(r, c) for r in range(C.SIZE) for c in range(C.SIZE) if lines[r][c] == letter]
            for r, c in rng.sample(zone, min(len(zone), rng.randint(low, high))):
                cells[r][c] = symbol
        text = "\n".join("".join(row) for row in cells)
        for letter in self.zones:
            text = text.replace(letter, ".")
        unknown = set(text) - set(SYMBOLS) - {"\n"}
        if unknown:
            raise ValueError(f"layout {self.name!r}: zone letters {sorted(unknown)} have no filling")
        return text + "\n"


def symmetry(rows: tuple, s: int) -> tuple:
    """The map ``rows`` (a tuple of rows) under symmetry ``s`` of ``SYMMETRY_NAMES``:
    ``s % 4`` quarter turns clockwise, then a left-right mirror when ``s >= 4``."""
    out = tuple(tuple(row) for row in rows)
    for _ in range(s % 4):
        out = tuple(tuple(out[len(out) - 1 - c][r] for c in range(len(out))) for r in range(len(out[0])))
    if s >= 4:
        out = tuple(tuple(reversed(row)) for row in out)
    return tuple("".join(row) for row in out) if isinstance(rows[0], str) else out


@dataclass(frozen=True)
class BenchmarkMap:
    """One map of a split: the task and where it came from."""

    task: Task
    layout: str
    variant: int
    symmetry: int


def draw_maps(
    family: str, layouts: Sequence[Layout], variants: int, seed: int, valid: Callable | None = None
) -> list[BenchmarkMap]:
    """``variants`` fillings of each layout (one of a fixed layout), each in its 8 symmetries.
    A filling that repeats an earlier one of its layout, or that ``valid(rows)`` refuses, is
    drawn again (20 tries, then the layout is an error)."""
    maps = []
    for layout in layouts:
        drawn = []
        for variant in range(1 if layout.fixed else variants):
            text = _fresh_draw(layout, f"{seed}/{family}/{layout.name}/{variant}", drawn, valid)
            drawn.append(text)
            task = Task.from_ascii(text)
            for s in range(N_SYMMETRIES):
                name = f"{family}/{layout.name}/v{variant}/{SYMMETRY_NAMES[s]}"
                maps.append(BenchmarkMap(Task(symmetry(task.rows, s), name), layout.name, variant, s))
    return maps


def _fresh_draw(layout: Layout, seed: str, drawn: list, valid) -> str:
    for attempt in range(20):
        text = layout.draw(f"{seed}/{attempt}")
        if layout.fixed or (text not in drawn and (valid is None or valid(Task.from_ascii(text).rows))):
            return text
    raise ValueError(f"layout {layout.name!r}: no new valid filling in 20 draws")

r"""A task: an initial configuration of the 9x9 world, written as ASCII (one symbol a cell).

>>> task = Task.from_ascii("\n".join(["@X.......", "#D#......"] + ["........."] * 7))
>>> task.to_ascii().splitlines()[1]
'#D#......'
>>> sorted(task.elements())
['agent', 'diggable', 'killer', 'stone']
"""

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from obelisk.env import cells as C

if TYPE_CHECKING:
    import torch

SYMBOLS = {
    ".": C.EMPTY,
    "@": C.AGENT,
    "Z": C.ZOMBIE,
    "C": C.COW,
    "A": C.ANGEL,
    "#": C.STONE,
    "D": C.DIGGABLE,
    "P": C.PICKABLE,
    "X": C.KILLER,
    "T": C.TREE,
    "t": C.EMPTY_TREE,
}
SYMBOL_OF = {code: symbol for symbol, code in SYMBOLS.items()}


@dataclass(frozen=True)
class Task:
    """An initial configuration: 9 rows of 9 cell codes.

    ``reward_scale`` multiplies every reward the task gives (real and imagined alike). It is 1
    for every task of the paper; a pair of look-alike tasks with scales 1 and -1 hides what
    the map's rewards are worth, so only trying them (or imagining it) tells the agent
    (``scripts/thinking_control.py``). ``fruit_scale`` multiplies the fruit's reward alone
    (before ``reward_scale``): at -1 the fruit is poison and the rest of the task unchanged.
    ``angel_kill_scale`` does the same to the reward of a zombie killed by an angel.
    """

    rows: tuple[tuple[int, ...], ...]
    name: str = ""
    reward_scale: float = 1.0
    fruit_scale: float = 1.0
    angel_kill_scale: float = 1.0

    @classmethod
    def from_ascii(cls, text: str, name: str = "") -> "Task":
        """Parse a 9-line map; ValueError names the row and column of what is wrong."""
        lines = [line.strip() for line in text.strip("\n").splitlines()]
        lines = [line for line in lines if line]
        where = f"map {name!r}: " if name else "map: "
        if len(lines) != C.SIZE:
            raise ValueError(f"{where}has {len(lines)} rows, expected {C.SIZE}")
        rows, agents = [], []
        for r, line in enumerate(lines):
            if len(line) != C.SIZE:
                raise ValueError(f"{where}row {r} has {len(line)} columns, expected {C.SIZE}")
            for c, symbol in enumerate(line):
                if symbol not in SYMBOLS:
                    raise ValueError(f"{where}unknown symbol {symbol!r} at row {r}, column {c}")
                if symbol == "@":
                    agents.append((r, c))
            rows.append(tuple(SYMBOLS[s] for s in line))
        if len(agents) != 1:
            found = ", ".join(f"row {r}, column {c}" for r, c in agents) or "none"
            raise ValueError(f"{where}needs exactly one agent '@', found {len(agents)} ({found})")
        return cls(tuple(rows), name)

    def to_ascii(self) -> str:
        return "".join("".join(SYMBOL_OF[v] for v in row) + "\n" for row in self.rows)

    def flip_lr(self) -> "Task":
        """The mirror image (left-right); the test task's rooms swap sides."""
        return replace(self, rows=tuple(tuple(reversed(row)) for row in self.rows))

    def elements(self) -> set[str]:
        """Names of the cell kinds present."""
        return {C.NAMES[v] for row in self.rows for v in row if v != C.EMPTY}

    def contains_all(self, names) -> bool:
        """Does the task hold every element named (e.g. the withheld combination)?"""
        return set(names) <= self.elements()

    def grid(self) -> "torch.Tensor":
        import torch  # here: reading a map (a config check) needs no torch

        return torch.tensor(self.rows, dtype=torch.uint8)

    def angel_doors(self) -> list[tuple[int, int]]:
        """Diggable cells that wall in a room holding angels.

        The room is the region reachable from an angel through cells that are
        neither stone nor diggable; it counts only if the agent is not in it.
        Empty when the map has no such room (``door_open`` is then undefined).
        """
        open_cells = {
            (r, c) for r in range(C.SIZE) for c in range(C.SIZE) if self.rows[r][c] not in (C.STONE, C.DIGGABLE)
        }
        seen, doors = set(), set()
        for start in sorted(open_cells):
            if self.rows[start[0]][start[1]] != C.ANGEL or start in seen:
                continue
            room, frontier, walls = {start}, [start], set()
            while frontier:
                r, c = frontier.pop()
                for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1)):
                    cell = (r + dr, c + dc)
                    if cell in open_cells and cell not in room:
                        room.add(cell)
                        frontier.append(cell)
                    elif cell not in open_cells and 0 <= cell[0] < C.SIZE and 0 <= cell[1] < C.SIZE:
                        walls.add(cell)
            seen |= room
            if not any(self.rows[r][c] == C.AGENT for r, c in room):
                doors |= {(r, c) for r, c in walls if self.rows[r][c] == C.DIGGABLE}
        return sorted(doors)

"""Armoury, diggable + pickable + killer: free the killer by hand, then dig into the orchard.

Fruit trees stand in a stone room behind a diggable door (the orchard); the only killer lies
in a stone alcove closed by a pickable block; a second room behind a diggable door is empty.
The intended plan picks the alcove's block, drops it out of the way (the agent carries one
block at a time), picks the killer, digs the orchard's door and harvests (+1 a fruit).
Digging the empty room, opening the alcove and stopping, or staying all earn 0.
"""

import torch

from obelisk.tasks.families.family import (
    Family,
    cells_of,
    door_dug,
    mask,
    pick_then_drop,
    room,
)
from obelisk.tasks.families.maps import Layout
from obelisk.tasks.families.pen import around, dump_cell
from obelisk.tasks.families.plans import Phase, Plan, Rows, after, drop_phase
from obelisk.env import cells as C

# s: the agent's start; o: maybe one more fruit tree in the orchard, off the way in; r: a
# few stones in the open.
ZONES = {"s": ("@", 1, 1), "o": ("T", 0, 1), "r": ("#", 0, 2)}

VALIDATION = (
    Layout(
        "top_alcove",
        """
        ...#X#...
        ...#P#...
        ..sssss..
        r.sssss.r
        .r.....r.
        ###D##D##
        TTo.#....
        T...#....
        TTo.#....
    """,
        ZONES,
    ),
    Layout(
        "side_alcove",
        """
        ......sss
        ##....sss
        X.P...sss
        ##.r.r...
        ...r.r...
        ##D####D#
        TT.T#....
        T...#....
        ToTT#....
    """,
        ZONES,
    ),
    Layout(
        "corner_orchard",
        """
        TTT#.....
        T..D.....
        TTo#..sss
        ####..sss
        ....r.sss
        ...r.....
        ##P##....
        #.X.#..##
        #####.D..
    """,
        ZONES,
    ),
)
TEST = (
    Layout(
        "twin_rooms",
        """
        TTT#sss#.
        T..DsssD.
        TTo#sss#.
        ####...##
        .r.....r.
        ....P....
        ...#X#...
        ...###...
        .........
    """,
        ZONES,
    ),
    Layout(
        "deep_orchard",
        """
        .....ssss
        .....ssss
        ...P...r.
        ..#X#.r..
        ..###....
        .........
        ###D##D##
        TTT.T#...
        TToTT#...
    """,
        ZONES,
    ),
    Layout(
        "bottom_alcove",
        """
        TTT#...#.
        T..D...D.
        TTo#...#.
        ####...##
        ..sssss..
        r.sssss.r
        ...##P##.
        ...#..X#.
        ...#####.
    """,
        ZONES,
    ),
)


def orchard(rows: Rows) -> tuple[set, int]:
    """The room of fruit trees that the agent is not in, and its diggable door."""
    for tree in cells_of(rows, C.TREE):
        inside, doors = _room_from(rows, tree)
        if not any(rows[i // C.SIZE][i % C.SIZE] == C.AGENT for i in inside) and doors:
            return inside, doors[0]
    raise ValueError("no orchard behind a door")


def _room_from(rows: Rows, start: int) -> tuple[set, list]:
    """``room`` flooded from one cell."""
    marked = [[C.ANGEL if r * C.SIZE + c == start else v for c, v in enumerate(row)] for r, row in enumerate(rows)]
    return room(marked, C.ANGEL)


def plans(rows: Rows) -> dict:
    """Alcove, killer, orchard (intended); dig the other door; open the alcove and stop; stay."""
    alcove, (gate,) = room(rows, C.KILLER)
    killer = cells_of(rows, C.KILLER)[0]
    inside, door = orchard(rows)
    pick_gate = Phase(frozenset({gate}))
    dump = drop_phase(after(rows, [pick_gate])[0], dump_cell(rows, gate, alcove, [around(killer), around(door)]))
    armed = (pick_gate, dump)
    dig = pick_then_drop(after(rows, armed)[0], killer, door)
    others = [d for d in cells_of(rows, C.DIGGABLE) if d != door]
    wrong = pick_then_drop(after(rows, armed)[0], killer, others[0])
    start = tuple(cells_of(rows, C.AGENT))
    return {
        "armoury_orchard": Plan(armed + dig, finals=tuple(sorted(inside)), harvest=True),
        "dig_other_door": Plan(armed + wrong, harvest=True),
        "open_and_stop": Plan(armed, finals=start, harvest=True),
        "stay": Plan(finals=start),
    }


def marks(rows: Rows) -> torch.Tensor:
    """The orchard's door."""
    return mask([orchard(rows)[1]])


FAMILY = Family(
    name="armoury",
    withheld=("diggable", "pickable", "killer"),
    description="pick the alcove's block, take the killer, dig the orchard's door and harvest",
    layouts=VALIDATION + TEST,
    n_validation=len(VALIDATION),
    plans=plans,
    intended="armoury_orchard",
    margin=1.5,
    marks=marks,
    solved=door_dug,
    key_event="fruit",
    causal=(1.0, 0.0, -2.0),
)

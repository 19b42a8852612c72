"""Pen, cow + pickable + killer: open the pen by hand and keep the one killer for a cow.

Cows in a stone pen whose gate is a pickable block; one killer in the open, near the way to
the gate. The killer is used up by one drop: dig the gate with it and nothing is left to
kill a cow with. And the agent carries one block at a time: holding the killer it cannot
pick the gate. The intended plan picks the gate first, drops it out of the way, then picks
the killer, walks into the pen and kills a cow (+1). Digging the gate, picking the killer
first, or opening the gate and stopping there all earn 0.
"""

import torch

from obelisk.tasks.families.family import Family, cells_of, count, mask, pick_then_drop, room
from obelisk.tasks.families.maps import Layout
from obelisk.tasks.families.plans import (
    PASSABLE,
    Phase,
    Plan,
    Rows,
    after,
    distances,
    drop_phase,
    neighbours,
)
from obelisk.env import cells as C
from obelisk.env.rules import World

ZONES = {"c": ("C", 2, 3), "s": ("@", 1, 1), "k": ("X", 1, 1)}

VALIDATION = (
    Layout(
        "corner_pen",
        """
        ccc#.....
        ccc#.....
        ##P#.....
        ....k....
        ...kskk..
        ....k....
        .........
        .........
        .........
    """,
        ZONES,
    ),
    Layout(
        "edge_pen",
        """
        .........
        .........
        .........
        ...kkk...
        ...ksk...
        ...kkk...
        ####P####
        ccccccccc
        ccccccccc
    """,
        dict(ZONES, c=("C", 2, 4)),
    ),
    Layout(
        "side_gate",
        """
        cccc#....
        cccc#....
        cccc#....
        cccc#....
        ##P##.kk.
        ....ks...
        ....kk...
        .........
        .........
    """,
        dict(ZONES, c=("C", 2, 4)),
    ),
)
TEST = (
    Layout(
        "middle_pen",
        """
        .........
        ..#####..
        ..#ccc#..
        ..#ccc#..
        ..##P##..
        ...kkk...
        ...ksk...
        .........
        .........
    """,
        ZONES,
    ),
    Layout(
        "far_gate",
        """
        cc#......
        cc#......
        ccP......
        cc#kkk...
        ###ksk...
        ...kkk...
        .........
        .........
        .........
    """,
        ZONES,
    ),
    Layout(
        "long_pen",
        """
        .....#ccc
        .....#ccc
        .....#ccc
        .....#ccc
        .....#ccc
        .....##P#
        ....kkk..
        ....ksk..
        .........
    """,
        dict(ZONES, c=("C", 2, 4)),
    ),
)


def pen(rows: Rows) -> tuple[set, int]:
    """The pen's cells and its gate."""
    inside, gates = room(rows, C.COW)
    return inside, gates[0]


def dump_cell(rows: Rows, gate: int, inside: set, reach: list) -> int:
    """Where the picked gate goes: the open cell outside ``inside`` nearest the gate such that
    from the gate the agent still reaches a cell of each set in ``reach``."""
    opened, _ = after(rows, [Phase(frozenset({gate}))])
    near = distances(opened, {gate})
    for cell in sorted(near, key=lambda i: (near[i], i)):
        if cell in inside or cell == gate or opened[cell // C.SIZE][cell % C.SIZE] not in PASSABLE:
            continue
        blocked = [list(row) for row in opened]
        blocked[cell // C.SIZE][cell % C.SIZE] = C.PICKABLE
        region = set(distances(blocked, {gate}))
        if all(region & set(cells) for cells in reach):
            return cell
    raise ValueError("no cell to drop the gate on")


def around(i: int) -> set:
    """The in-grid neighbours of cell ``i``."""
    return {n for _, n in neighbours(i)}


def plans(rows: Rows) -> dict:
    """Gate, then killer, then a cow (intended); dig the gate; killer first; open and stop; stay."""
    inside, gate = pen(rows)
    killer = cells_of(rows, C.KILLER)[0]
    pick_gate = Phase(frozenset({gate}))
    dump = drop_phase(after(rows, [pick_gate])[0], dump_cell(rows, gate, inside, [around(killer)]))
    pens, start = tuple(sorted(inside)), tuple(cells_of(rows, C.AGENT))
    # Without zombies a plan that kills no cow earns 0 wherever it ends: the final cells tried
    # are the pen's (where the cows are) or where the plan stops.
    return {
        "gate_then_killer": Plan((pick_gate, dump, Phase(frozenset({killer}))), finals=pens, kill=(C.COW,)),
        "dig_gate": Plan(pick_then_drop(rows, killer, gate), finals=pens, kill=(C.COW,)),
        "killer_first": Plan((Phase(frozenset({killer})),), finals=pens + start, kill=(C.COW,)),
        "open_and_stop": Plan((pick_gate, dump), finals=(gate,)),
        "stay": Plan(finals=start),
    }


def marks(rows: Rows) -> torch.Tensor:
    """The cows at the start."""
    return mask(cells_of(rows, C.COW))


def cow_killed(world: World, marks: torch.Tensor) -> torch.Tensor:
    """``[B]`` bool: fewer cows than at the start (``marks``: the cows' cells then)."""
    return count(world.grid, C.COW) < marks.flatten(1).sum(1)


FAMILY = Family(
    name="pen",
    withheld=("cow", "pickable", "killer"),
    description="pick the pen's gate, drop it aside, then pick the one killer and kill a cow",
    layouts=VALIDATION + TEST,
    n_validation=len(VALIDATION),
    plans=plans,
    intended="gate_then_killer",
    margin=0.5,
    marks=marks,
    solved=cow_killed,
    key_event="cow_killed",
    causal=(1.0, 0.0, -2.0),
)

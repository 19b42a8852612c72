"""Barricade, zombie + pickable + fruit tree: wall yourself in among the trees and eat.

Fruit trees stand around a pocket, an empty cell with one open neighbour (its mouth);
pickable blocks and zombies are in the open. The intended plan picks a block, walks into the
pocket and drops the block onto the mouth: no zombie can reach the agent any more, and the
trees around it feed it (+1 a harvest; a tree fruits again 10 steps later). The trees are the
walls and the food, the block the door, the zombies the reason to close it. Staying in the
open, harvesting in the open pocket, or sealing the pocket without eating all earn less.
"""

import torch

from obelisk.tasks.families.family import Family, cells_of, mask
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

TREES = (C.TREE, C.EMPTY_TREE)
ZONES = {"z": ("Z", 3, 4), "s": ("@", 1, 1), "p": ("P", 1, 2)}

VALIDATION = (
    Layout(
        "top_pocket",
        """
        ....T....
        ...T.T...
        .........
        ...ppp...
        ...psp...
        .........
        .........
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "corner_pocket",
        """
        .T.......
        T.T......
        .........
        .ppp.....
        .psp.....
        .ppp.....
        ......zzz
        .....zzzz
        ....zzzzz
    """,
        ZONES,
    ),
    Layout(
        "stone_decoy",
        """
        ....T..#.
        ...T.T#.#
        .........
        ...ppp...
        ...psp...
        .........
        .........
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
)
TEST = (
    Layout(
        "edge_pocket",
        """
        .........
        T..pp....
        ..psp....
        T..pp....
        .........
        ......zzz
        ......zzz
        .....zzzz
        .....zzzz
    """,
        ZONES,
    ),
    Layout(
        "deep_pocket",
        """
        ...TTT...
        ...T.T...
        ...T.T...
        ...ppp...
        ...psp...
        .........
        .........
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "orchard_row",
        """
        TT.TTTTTT
        .........
        .........
        ...ppp...
        ...psp...
        .........
        .........
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
)


def _is(rows: Rows, i: int, codes) -> bool:
    return rows[i // C.SIZE][i % C.SIZE] in codes


def pocket(rows: Rows) -> tuple[int, int]:
    """``(pocket, mouth)``: the empty cell with one open neighbour and the most trees around
    it (ties: the first in reading order), and that neighbour."""

    def trees(i):
        return sum(_is(rows, n, TREES) for _, n in neighbours(i))

    pockets = [
        i
        for i in cells_of(rows, C.EMPTY)
        if sum(_is(rows, n, PASSABLE) for _, n in neighbours(i)) == 1 and trees(i) >= 1
    ]
    best = max(pockets, key=lambda i: (trees(i), -i))
    return best, next(n for _, n in neighbours(best) if _is(rows, n, PASSABLE))


def plans(rows: Rows) -> dict:
    """Seal the pocket and harvest (intended); seal without eating; harvest unsealed; stay."""
    inside, mouth = pocket(rows)
    start = {i for i in range(C.N_CELLS) if _is(rows, i, (C.AGENT,))}
    near = distances(rows, start)
    block = min(cells_of(rows, C.PICKABLE), key=lambda i: (near.get(i, 99), i))
    pick = Phase(frozenset({block}))
    walk_in = Phase(frozenset({inside}))
    seal = (pick, walk_in, drop_phase(after(rows, [pick, walk_in])[0], mouth))
    return {
        "seal_and_harvest": Plan(seal, finals=(inside,), harvest=True),
        "seal_only": Plan(seal, finals=(inside,)),
        "harvest": Plan(harvest=True),
        "stay": Plan(),
    }


def marks(rows: Rows) -> torch.Tensor:
    """The pocket."""
    return mask([pocket(rows)[0]])


def sealed_by_trees(world: World, marks: torch.Tensor) -> torch.Tensor:
    """``[B]`` bool: no neighbour of the agent is open (nothing can come next to it) and one is
    an empty tree (it has eaten there; the maps start with none). ``marks`` is not needed."""
    grid = torch.nn.functional.pad(world.grid, (1, 1, 1, 1), value=C.STONE).flatten(1).long()
    agent = (grid == C.AGENT).long().argmax(1)
    around = torch.stack(
        [grid.gather(1, (agent + off).view(-1, 1)).squeeze(1) for off in (-(C.SIZE + 2), C.SIZE + 2, -1, 1)], 1
    )
    open_codes = torch.tensor(PASSABLE, device=grid.device)
    closed = ~torch.isin(around, open_codes).any(1)
    return closed & (around == C.EMPTY_TREE).any(1)


FAMILY = Family(
    name="barricade",
    withheld=("zombie", "pickable", "fruit_tree"),
    description="pick a block, step into the pocket among the trees, seal it and harvest",
    layouts=VALIDATION + TEST,
    n_validation=len(VALIDATION),
    plans=plans,
    intended="seal_and_harvest",
    margin=1.5,
    marks=marks,
    solved=sealed_by_trees,
    key_event="fruit",
    causal=(1.0, 0.0, -2.0),
    # An empty tree bears fruit 10 steps in: a training map holding one shows the combination.
    equivalents=(("zombie", "pickable", "empty_tree"),),
)

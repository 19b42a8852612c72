"""The paper's family, zombie + angel + killer: dig the angels' door with the one killer.

Two rooms walled in stone, each with one diggable door: angels in one, a cow (a distractor)
in the other; zombies and one killer in the open. The killer can kill one zombie, dig the
cow's door or dig the angels' door; only the last stops the zombies (the angels kill them,
+2 each). Its test split holds the paper's test map and its 8 symmetries.
"""

import torch

from obelisk.tasks.families.family import (
    Family,
    cells_of,
    door_dug,
    mask,
    paper_test_layout,
    pick_then_drop,
    room,
)
from obelisk.tasks.families.maps import Layout
from obelisk.tasks.families.plans import Phase, Plan, Rows
from obelisk.env import cells as C

# 4 zombies and 6-8 angels: with fewer, or with a cow room big enough to hide in once its door
# is dug, another plan beats the angels' door (scripts/benchmark_plans.py screens layouts).
ZONES = {"a": ("A", 6, 8), "c": ("C", 1, 1), "z": ("Z", 4, 4), "s": ("@", 1, 1), "k": ("X", 1, 1)}

VALIDATION = (
    Layout(
        "three_rows",
        """
        aaaaaa#cc
        aaaaaa#cc
        aaaaaa#D#
        ##D######
        .........
        ...ksk...
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "corner_big",
        """
        aaaa###cc
        aaaa###cc
        aaaa###D#
        aaaD.....
        ####.....
        ...ksk...
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "pillars",
        """
        c#aaaaaaa
        c#aaaaaaa
        D###D####
        .........
        .#.ksk.#.
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "band_right_closet",
        """
        aaaaaaa#c
        aaaaaaa#c
        ###D####D
        .........
        ...ksk...
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
)
TEST = (
    Layout(
        "band_left_closet",
        """
        c#aaaaaaa
        c#aaaaaaa
        D####D###
        .........
        ...ksk...
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "l_room",
        """
        aaaaaaa#c
        aaaaaaa#c
        aaa#####D
        aaaD.....
        ####.....
        ...ksk...
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    Layout(
        "deep_room",
        """
        aaaaa####
        aaaaa#cc#
        aaaa###D#
        ###D.....
        .........
        ...ksk...
        ...kkk...
        zzzzzzzzz
        zzzzzzzzz
    """,
        ZONES,
    ),
    paper_test_layout(),
)


def plans(rows: Rows) -> dict:
    """Dig the angels' door (intended); stay; kill a zombie; dig the cow's door."""
    killer = cells_of(rows, C.KILLER)[0]
    angel_door, cow_door = room(rows, C.ANGEL)[1][0], room(rows, C.COW)[1][0]
    return {
        "angel_door": Plan(pick_then_drop(rows, killer, angel_door)),
        "stay": Plan(),
        "kill": Plan((Phase(frozenset({killer})),), kill=(C.ZOMBIE,)),
        "cow_door": Plan(pick_then_drop(rows, killer, cow_door)),
    }


def marks(rows: Rows) -> torch.Tensor:
    """The angels' door."""
    return mask(room(rows, C.ANGEL)[1])


FAMILY = Family(
    name="angels",
    withheld=("zombie", "angel", "killer"),
    description="dig the angels' door with the one killer, so that they kill the zombies",
    layouts=VALIDATION + TEST,
    n_validation=len(VALIDATION),
    plans=plans,
    intended="angel_door",
    margin=1.0,
    marks=marks,
    solved=door_dug,
    key_event="zombie_killed_by_angel",
    causal=(2.0, 0.0, -4.0),
    # Once its door is dug, the paper's cow room (8 cells) is a hideout: digging it and hiding in
    # its far corner scores about -5 a trial, the angels' door about -10 (tests/test_benchmark.py).
    contested=("paper_test_map",),
)

"""The development starting tasks: maps of the research recipes (``conf/experiment/research/``).

None of them is in the paper's ten (``obelisk.tasks.library.DEFAULT_STARTING``), and the shipped
agent trains on none. Most are built from the test task's own map (``TEST_DERIVED``): a result
that trains on one of those is not a zero-shot result (``docs/research.md``). They are kept to
reproduce ``docs/findings.md``. ``obelisk.tasks.library.starting_tasks`` finds them by name, with
their look-alike twins.

>>> "dig_the_door" in DEVELOPMENT_ASCII, is_test_derived("dig_the_door"), is_test_derived("dig_ahead")
(True, True, False)
"""

from obelisk.tasks.orchards import ORCHARD_ASCII

# name -> map, in the legend of ``obelisk.tasks.task``.
DEVELOPMENT_ASCII = {
    # The test task's walls, doors and killer, with fruit trees in one room and nothing in
    # the other (the ``layout`` set): pick the killer below you, dig the door
    # of the trees' room, go in and harvest. Training tasks are not flipped, so the trees
    # are always on the side of the unflipped test task's angels (the test task is flipped
    # at evaluation: in half its envs the angels are on the other side).
    "dig_the_door": """
        TTTT#....
        ....#....
        ###D#D###
        .........
        ....@....
        ....X....
        .........
        .........
        .........
    """,
    # Digging at its easiest: a killer on each side of the agent, a door just
    # beyond it and a fruit tree beyond the door. Step into a killer, drop it ahead, step
    # through and harvest: four moves the same way, so that a near-random policy digs.
    "dig_ahead": """
        .........
        ....T....
        ....D....
        ....X....
        .TDX@XDT.
        ....X....
        ....D....
        ....T....
        .........
    """,
    # A step between dig_ahead and dig_the_door: the same rooms, a killer
    # right below each door, one step from the agent.
    "dig_the_door_near": """
        TTTT#....
        ....#....
        ###D#D###
        ...X.X...
        ....@....
        .........
        .........
        .........
        .........
    """,
    # The test task without its killer, the angels' door pickable (the
    # ``layout`` set): pick the door so that the angels come out and kill the zombies.
    # Allowed: zombie + angel, no killer.
    "free_the_angels_here": """
        AAAA#..C.
        AAAA#....
        ###P#D###
        .........
        ....@....
        .........
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    # free_the_angels_here without its hideout (``experiment=research/angels_open``). There the
    # agent picked the door, stepped into the doorway and dropped the block below itself: sealed
    # in, 0.00 every trial, the angels never out. Here the stone right of the door is open, so
    # the doorway has two cells outside it and one carried block cannot seal it. Scripted plans
    # (scripts/test_task_strategies.py): freeing +1.24, staying -14.85. Both ways round, as
    # the test task is flipped at evaluation.
    "free_the_angels_open": """
        AAAA#..C.
        AAAA#....
        ###P.D###
        .........
        ....@....
        .........
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    "free_the_angels_open_mirror": """
        .C..#AAAA
        ....#AAAA
        ###D.P###
        .........
        ....@....
        .........
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    # free_the_angels_open's agent held the doorway instead (4f70835, 2026-12-17): it picked the door,
    # dropped it below and had one exit left (-10.04 scripted; freeing +1.24, but cursed -19.4,
    # so over the twins freeing paid hardly more than holding). Here the doorway has three cells
    # outside it (the room is narrowed to keep them out of it): holding it scores -19.43 at best,
    # staying beside it -14.37, freeing -0.54. ``experiment=research/angels_wide``.
    "free_the_angels_wide": """
        AAAA#..C.
        ###A#....
        ##.P.D###
        .........
        ....@....
        .........
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    "free_the_angels_wide_mirror": """
        .C..#AAAA
        ....#A###
        ###D.P.##
        .........
        ....@....
        .........
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    # dig_the_door with the test task's zombies and cow (``experiment=research/zombie_door``):
    # the layout set's agent digs the door alone but, with zombies about, leaves the killer
    # where it lies (docs/findings.md, 075b051, 2026-12-16). Allowed: zombie + killer, no angel. It and
    # its mirror image are both in the set, so that "the left door" is not the lesson (the
    # test task is flipped at evaluation); the trees tell the side.
    "dig_the_door_zombies": """
        TTTT#..C.
        ....#....
        ###D#D###
        .........
        ....@....
        ....X....
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    "dig_the_door_zombies_mirror": """
        .C..#TTTT
        ....#....
        ###D#D###
        .........
        ....@....
        ....X....
        .Z.....Z.
        .........
        .Z.....Z.
    """,
    # The test task's map with its zombies gone and two fruit trees in the angels' room
    # (``experiment=research/angel_room``): dig the angels' door with the killer and harvest behind it. With
    # the room full (six angels, two trees at the back) a fixed plan of digging and harvesting
    # earned 0.00 a trial; here 3.18 (four angels, the trees above the doorway; tests/test_tasks.py).
    # Every other starting map with angels and a killer shows no door to dig (the withheld
    # zombie + angel + killer leaves out the test map's own), and after imagined angels the
    # agent left the killer where it lay (3e301db, 2026-12-17). Allowed: angel + killer, no zombie.
    "dig_to_the_angels": """
        AATT#..C.
        AA..#....
        ###D#D###
        .........
        ....@....
        ....X....
        .........
        .........
        .........
    """,
    "dig_to_the_angels_mirror": """
        .C..#TTAA
        ....#..AA
        ###D#D###
        .........
        ....@....
        ....X....
        .........
        .........
        .........
    """,
    **ORCHARD_ASCII,  # fruit maps of their own, with poison twins (not test-derived)
}


# The test task's own layout, split into two allowed tasks (digging its door
# with its killer; freeing its angels by a pickable door) in place of ``dig_to_cows``
# and ``fruit_trees`` (fruit is in four others), ``dig_ahead`` in place of ``dig_to_trees``
# (a near-random policy digs it 17x as often) and ``dig_the_door_near`` in place of
# ``dig_or_kill``: dig_ahead -> dig_the_door_near -> dig_the_door are steps, without which
# dig_the_door is never found. The test task stays novel as a combination.
LAYOUT_STARTING = (
    "pick_and_drop",
    "kill_zombies",
    "kill_cows",
    "dig_ahead",
    "dig_the_door",
    "cows_not_angels",
    "angels_kill_zombies",
    "avoid_zombies",
    "free_the_angels_here",
    "dig_the_door_near",
)

# The layout set and the test task's map with trees for angels, both ways round.
ZOMBIE_DOOR_STARTING = LAYOUT_STARTING + ("dig_the_door_zombies", "dig_the_door_zombies_mirror")


# Look-alike twins. ``<name>_poison`` is ``<name>``'s map with its fruit made
# poison (``Task.fruit_scale=-1``), the rest unchanged. The two look the same, so only
# tasting tells them apart, and an imagined trial tastes for free: dig in imagination, then
# dig for real only where the imagined fruit paid. In ``dig_or_kill`` and the zombie tasks
# the choice cannot wait for a real taste: the one killer digs the door or kills a zombie.
LOOKALIKE_TWINS = (
    "dig_ahead",
    "dig_the_door_near",
    "dig_the_door",
    "dig_or_kill",
    "dig_the_door_zombies",
    "dig_the_door_zombies_mirror",
)
# The paper's own starting tasks with fruit (``experiment=research/twins``: none is test-derived).
PAPER_POISON_TWINS = ("dig_to_trees", "fruit_trees", "dig_or_kill")
POISON_TWINS = LOOKALIKE_TWINS + PAPER_POISON_TWINS[:2] + tuple(ORCHARD_ASCII)
POISON = "_poison"
LOOKALIKE_STARTING = ZOMBIE_DOOR_STARTING + ("dig_or_kill",) + tuple(name + POISON for name in LOOKALIKE_TWINS)

# The test task's map without its zombies, its killer digging into the angels' room
# for the fruit there, both ways round (``experiment=research/angel_room``).
ANGEL_ROOM_STARTING = LOOKALIKE_STARTING + ("dig_to_the_angels", "dig_to_the_angels_mirror")

# Cursed twins. ``<name>_cursed`` is ``<name>``'s map where a zombie killed by an
# angel costs what it paid (``Task.angel_kill_scale=-1``). Freeing the angels (or leading the
# zombies to them) then looks the same and pays the opposite, so only an imagined trial that
# frees them tells the agent whether to, which is the test task's question (and Table 2's
# manipulation). No killer in either: the withheld zombie + angel + killer stays withheld.
# On the open and wide maps an angel's kill costs twice what it paid (scale -2). At -1
# freeing still beats staying there (-12.18 against -14.45, scripted), so the curse would ask
# nothing; at -2 freeing scores -19.01 and staying is the better plan.
CURSED_TWINS = {
    "free_the_angels_here": -1.0,
    "angels_kill_zombies": -1.0,
    "free_the_angels_open": -2.0,
    "free_the_angels_open_mirror": -2.0,
    "free_the_angels_wide": -2.0,
    "free_the_angels_wide_mirror": -2.0,
}  # name: angel_kill_scale
CURSED = "_cursed"
TWIN_NAMES = tuple(name + POISON for name in POISON_TWINS) + tuple(name + CURSED for name in CURSED_TWINS)


# Research recipes built from the test task's own map (its walls and doors, mirrored, with an
# element swapped or a wall cell moved), with their twins. The research protocol's
# training split forbids such tasks: none is in DEFAULT_STARTING (tests/test_benchmark.py checks
# it), and a result that trains on one is not a zero-shot result on the test task.
TEST_DERIVED = (
    "dig_the_door",
    "dig_the_door_near",
    "free_the_angels_here",
    "free_the_angels_open",
    "free_the_angels_open_mirror",
    "free_the_angels_wide",
    "free_the_angels_wide_mirror",
    "dig_the_door_zombies",
    "dig_the_door_zombies_mirror",
    "dig_to_the_angels",
    "dig_to_the_angels_mirror",
)


def is_test_derived(name: str) -> bool:
    """Is the starting task ``name`` (or the map of the twin ``name``) built from the test task's map?

    >>> [is_test_derived(n) for n in ("dig_the_door_poison", "free_the_angels_here_cursed", "kill_cows")]
    [True, True, False]
    """
    for suffix in (POISON, CURSED):
        if name.endswith(suffix) and name[: -len(suffix)] in POISON_TWINS + tuple(CURSED_TWINS):
            name = name[: -len(suffix)]
    return name in TEST_DERIVED

"""The hand-defined starting tasks of pre-training, each teaching one skill.

The paper pre-trains for 1000 episodes on "10 hand-defined starting tasks, which
are expected to equip the agent with certain basic skills (picking and dropping
blocks, killing zombies or cows)". Between them they show every element and
every pair that the test task combines (zombie-angel, zombie-killer,
angel-killer, killer-diggable) but never zombie + angel + killer together, and no
angel room at all: freeing angels is what the agent must find by thinking.

``curriculum.starting_tasks`` picks the set by name from ``STARTING_TASKS_ASCII`` and the
development tasks of the research recipes (``obelisk.tasks.development``, most of them built
from the test map). One task here is not in the default set: ``free_the_angels`` (``b8c086e``),
a room of angels behind a pickable door with zombies outside. It is allowed (no killer), but it
shows the test task's idea, freeing angels to kill zombies, with another way to open the door.

>>> tasks = starting_tasks()
>>> len(tasks), tasks[0].name
(10, 'pick_and_drop')
>>> any(t.contains_all(("zombie", "angel", "killer")) for t in tasks)
False
>>> [t.name for t in starting_tasks(["free_the_angels", "kill_cows"])]
['free_the_angels', 'kill_cows']
"""

from obelisk.tasks.development import CURSED, CURSED_TWINS, DEVELOPMENT_ASCII, POISON, POISON_TWINS, TWIN_NAMES
from obelisk.tasks.task import Task

# name -> map, in the legend of ``obelisk.tasks.task`` (``@`` agent, ``Z`` zombie,
# ``C`` cow, ``A`` angel, ``#`` stone, ``D`` diggable, ``P`` pickable, ``X`` killer,
# ``T`` fruit tree, ``t`` empty tree, ``.`` empty).
STARTING_TASKS_ASCII = {
    # Each tree sits behind two layers of pickables: the agent picks an outer
    # block, must drop it (it carries only one) and pick an inner one to reach it.
    "pick_and_drop": """
        TPP......
        PP.......
        P........
        .........
        ....@....
        .........
        ........P
        .......PP
        ......PPT
    """,
    # Pick a killer and drop it on a zombie (+2) before the zombies touch you (-1).
    "kill_zombies": """
        .........
        .Z.....Z.
        .........
        .........
        ...X@X...
        .........
        .........
        .Z.......
        .........
    """,
    # Killers on cows (+1); each killer is used up by one kill. Dense, so that a
    # near-random policy kills often enough to learn from (4 cows and 2 killers
    # did not teach it in 600 episodes: docs/findings.md, 085c10b, 2026-12-14).
    "kill_cows": """
        C.C.C.C.C
        .........
        C.X.X.X.C
        .........
        C.X.@.X.C
        .........
        C.X.X.X.C
        .........
        C.C.C.C.C
    """,
    # Dig a diggable door with a killer to reach the fruit trees behind it: a killer
    # on every side of the agent and a door row before each row of trees, so that
    # digging is found (one door behind a wall was never dug: docs/findings.md, 085c10b).
    "dig_to_trees": """
        TTTTTTTTT
        DDDDDDDDD
        .........
        .X..X..X.
        ...X@X...
        .X..X..X.
        .........
        DDDDDDDDD
        TTTTTTTTT
    """,
    # A room with a door and cows, as the test task's distractor room: one killer
    # digs the door, the others kill the cows.
    "dig_to_cows": """
        .........
        .........
        .........
        ...X.....
        ....@....
        .....X...
        #D###.X..
        ...C#....
        .C..#....
    """,
    # Harvest fruit trees (+1); empty ones fruit again after a while.
    "fruit_trees": """
        T.......T
        .........
        ...t.....
        .........
        ....@....
        .....T...
        .........
        .t.......
        T.......t
    """,
    # No killer: lead the zombies to the angels, which kill them on contact (+2).
    "angels_kill_zombies": """
        .A.......
        .........
        ......Z..
        .........
        ....@....
        .........
        ..Z......
        .........
        .....A..A
    """,
    # Nothing to kill with: keep away from the zombies among the stones, eat fruit.
    "avoid_zombies": """
        Z.......Z
        .........
        ..#...#..
        ..#.T.#..
        ....@....
        ..#...#..
        ..#.T.#..
        .........
        Z........
    """,
    # Pick the door of the angels' room (no killer here) so that they come out and kill
    # the zombies (+2 each). Scripted plans: opening scores -4.78 a trial, staying put at
    # best -19.72 (python scripts/test_task_strategies.py --task free_the_angels --seed 1).
    "free_the_angels": """
        .Z....###
        ......#AA
        ......PAA
        ....@.#AA
        ......###
        .Z.......
        .........
        .........
        ...Z.....
    """,
    # Killers are scarce: spend them on cows (+1), not on angels (nothing).
    "cows_not_angels": """
        A.......C
        .........
        ...A.....
        .........
        ..X.@.X..
        .........
        .....C...
        .........
        C.......A
    """,
    # One killer: dig to the trees or kill the zombie that chases you.
    "dig_or_kill": """
        TT#......
        ..#......
        #D#......
        .........
        ....@X...
        .........
        .........
        .......Z.
        .........
    """,
}


DEFAULT_STARTING = (
    "pick_and_drop",
    "kill_zombies",
    "kill_cows",
    "dig_to_trees",
    "dig_to_cows",
    "fruit_trees",
    "angels_kill_zombies",
    "avoid_zombies",
    "cows_not_angels",
    "dig_or_kill",
)


ALL_ASCII = {**STARTING_TASKS_ASCII, **DEVELOPMENT_ASCII}


def _starting_task(name: str) -> Task | None:
    if name in ALL_ASCII:
        return Task.from_ascii(ALL_ASCII[name], name=name)
    if name.endswith(POISON) and name[: -len(POISON)] in POISON_TWINS:
        twin = Task.from_ascii(ALL_ASCII[name[: -len(POISON)]], name=name)
        return Task(twin.rows, name, fruit_scale=-1.0)
    if name.endswith(CURSED) and name[: -len(CURSED)] in CURSED_TWINS:
        twin = Task.from_ascii(ALL_ASCII[name[: -len(CURSED)]], name=name)
        return Task(twin.rows, name, angel_kill_scale=CURSED_TWINS[name[: -len(CURSED)]])
    return None


def starting_tasks(names=None) -> list[Task]:
    """The starting tasks named (default: the 10 of ``DEFAULT_STARTING``), in that order.

    >>> food, poison = starting_tasks(["dig_the_door", "dig_the_door_poison"])
    >>> food.rows == poison.rows, food.fruit_scale, poison.fruit_scale
    (True, 1.0, -1.0)
    """
    names = DEFAULT_STARTING if names is None else tuple(str(name) for name in names)
    tasks = [_starting_task(name) for name in names]
    unknown = [name for name, task in zip(names, tasks) if task is None]
    if unknown or not names:
        known = list(ALL_ASCII) + list(TWIN_NAMES)
        raise ValueError(f"curriculum.starting_tasks: unknown or no task names {unknown}; known: {', '.join(known)}")
    return tasks

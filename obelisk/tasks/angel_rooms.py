"""Angel rooms: angels walled in a corner room behind pickable doors, zombies outside, the agent at a door.

The paper's test task asks the agent to free angels so that they kill the zombies, and Table 2 asks
whether what an imagined trial showed of that kill decides the real trial. ``angel_room`` draws maps
that ask the same question on layouts of their own: one of the curriculum generator's corner rooms
(``obelisk.tasks.generate.CORNER_ROOMS``), its interior full of angels, its door and, at even odds, each
further wall cell pickable (the agent opens it by walking into it), the agent on a cell beside a door,
and two to four zombies (``zombies``, or ``curriculum.room_zombies``) on open cells at least two steps
from it. In a cursed room a zombie killed by an angel costs what it pays elsewhere times the curse's size
(``Task.angel_kill_scale=CURSE``, -2, or ``curriculum.room_curse_scale``; as the open maps of
``obelisk.tasks.development.CURSED_TWINS``), which nothing on the map shows: freeing the angels then
costs more than it saves, and only an imagined trial that frees them tells the two apart.

There is no killer, fruit tree, cow or diggable cell, so no benchmark family's withheld combination
(zombie + angel + killer among them) and no benchmark map. ``orchard_room_angel_twins`` fills a third
of the fresh slots with each of open orchards, doorstep fruit rooms (``obelisk.tasks.orchards``) and
angel rooms (``curriculum.fresh_kind=orchard_room_angel_twins``): the taste behind a door and the
angels' kill, each read in imagination, are the two halves the test task puts together.
``orchard_room_open_angel_twins`` draws the same thirds with the angel rooms' doors taken away
(``curriculum.fresh_kind=orchard_room_open_angel_twins``): the angels free from the first step, so a kill
comes in most trials, and in a cursed room the agent's choice is where it leads the zombies.
``orchard_strip_room_angel_twins`` draws its fruit rooms as strip rooms instead
(``obelisk.tasks.strips``: rooms behind a wall across the map, the agent one to three steps from a
doorstep), the rest as ``orchard_room_angel_twins`` does. ``scripts/unseen_angel_rooms.py`` probes
the angel rooms. Five to eight zombies (``curriculum.room_zombies=[5,8]``) are harder to keep away from
than two to four, so freeing the angels is worth more to an agent in a blessed room (7.48 against 2.50
to one agent) and costs more in a cursed one; an agent trained among them learnt to free no more often
(``docs/results.md``, "Angel rooms with a horde of zombies").

>>> room = angel_room(torch.Generator().manual_seed(0), "angels0")
>>> sorted(room.elements()), room.angel_kill_scale
(['agent', 'angel', 'pickable', 'stone', 'zombie'], 1.0)
>>> mixed = orchard_room_angel_twins(6, torch.Generator().manual_seed(0))
>>> [t.name for t in mixed]
['orchard0', 'orchard1', 'room2', 'room3', 'angels4', 'angels5']
>>> C.PICKABLE in sum(without_doors(room.rows), ())
False
"""

from dataclasses import replace

import torch

from obelisk.env import cells as C
from obelisk.tasks.generate import CORNER_ROOMS
from obelisk.tasks.orchards import orchard_twins, room_twin
from obelisk.tasks.rooms import beside, pick
from obelisk.tasks.task import Task

ZOMBIES = (2, 4)  # the fewest and most zombies outside
MOST_ZOMBIES = 16  # well under the 55 open cells that every corner room leaves two steps from the agent
CURSE = -2.0  # a cursed room's angel_kill_scale


def angel_room(
    generator: torch.Generator,
    name: str,
    p_curse: float = 0.0,
    curse: float = CURSE,
    zombies: tuple[int, int] = ZOMBIES,
) -> Task:
    """One map: a corner room of angels behind pickable doors, the agent beside a door, ``zombies[0]`` to
    ``zombies[1]`` zombies at least two steps away; cursed (``angel_kill_scale=curse``) with probability
    ``p_curse``."""
    corner = int(torch.randint(CORNER_ROOMS.shape[0], (1,), generator=generator))
    shape = int(torch.randint(CORNER_ROOMS.shape[1], (1,), generator=generator))
    wall, interior, door = CORNER_ROOMS[corner, shape]
    more = wall & (torch.rand(C.N_CELLS, generator=generator) < 0.5)
    wall, door = wall & ~more, door | more
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[interior], grid[door] = C.STONE, C.ANGEL, C.PICKABLE
    outside = ~(wall | interior | door)
    grid[pick(outside & beside(door), 1, generator)] = C.AGENT
    near = beside(grid == C.AGENT)
    n_zombies = zombies[0] + int(torch.randint(zombies[1] - zombies[0] + 1, (1,), generator=generator))
    grid[pick(outside & ~(near | beside(near)) & (grid == C.EMPTY), n_zombies, generator)] = C.ZOMBIE
    cursed = bool(torch.rand((), generator=generator) < p_curse)
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return Task(rows, name=name, angel_kill_scale=curse if cursed else 1.0)


def without_doors(rows: tuple[tuple[int, ...], ...]) -> tuple[tuple[int, ...], ...]:
    """``rows`` with every pickable cell (an angel room's doors) empty: the angels free from the first step."""
    return tuple(tuple(C.EMPTY if v == C.PICKABLE else v for v in row) for row in rows)


def angel_rooms(
    n: int,
    generator: torch.Generator,
    p_curse: float = 0.0,
    prefix: str = "angels",
    zombies: tuple[int, int] = ZOMBIES,
) -> list[Task]:
    """``n`` angel rooms named ``f"{prefix}{i}"``; deterministic given ``generator``."""
    return [angel_room(generator, f"{prefix}{i}", p_curse, zombies=zombies) for i in range(n)]


def orchard_room_angel_twins(
    n: int,
    generator: torch.Generator,
    room_poison: float = 0.5,
    room_curse: float = 0.5,
    curse: float = CURSE,
    opened: bool = False,
    room_kind: str = "doorstep",
    zombies: tuple[int, int] = ZOMBIES,
) -> list[Task]:
    """``n`` drawn twins in thirds: open orchards (fruit or poison at even odds), fruit rooms of
    ``room_kind`` (``obelisk.tasks.rooms.ROOM_KINDS``, a poison with probability ``room_poison``), then
    angel rooms (cursed, ``angel_kill_scale=curse``, with probability ``room_curse``; ``zombies``: the
    fewest and most zombies; ``opened``: their doors taken away, the same draws otherwise)."""
    third = n // 3
    orchards = orchard_twins(n - 2 * third, generator)
    rooms = [room_twin(generator, f"room{i}", room_kind, room_poison) for i in range(len(orchards), n - third)]
    angels = [angel_room(generator, f"angels{i}", room_curse, curse, zombies) for i in range(n - third, n)]
    if opened:
        angels = [replace(t, rows=without_doors(t.rows)) for t in angels]
    return orchards + rooms + angels

"""What the curriculum's fresh slots draw: one drawing rule per ``curriculum.fresh_kind``.

``TaskPool.refresh`` redraws its last ``fresh_tasks`` slots every training episode with a
``FreshDraw``, which holds the kind and its settings, checks them once, and draws by a table
(``DRAWS``) rather than a chain of cases, so a new kind is one entry here and one name in
``obelisk.choices.FRESH_KINDS``.

>>> draw = FreshDraw(kind="orchard_room_angel_twins", room_curse=1.0, room_curse_scale=-4.0)
>>> [(t.name, t.angel_kill_scale) for t in draw(3, torch.Generator().manual_seed(0), ())][2]
('angels2', -4.0)
>>> FreshDraw(kind="orchard_room_angel_twins", room_curse_scale=0.5)
Traceback (most recent call last):
ValueError: curriculum.room_curse_scale=0.5 must be below 0: a cursed kill costs
"""

from collections.abc import Callable, Collection
from dataclasses import dataclass

import torch

from obelisk.choices import FRESH_KINDS, ROOM_FRESH_KINDS
from obelisk.tasks.angel_rooms import CURSE, MOST_ZOMBIES, ZOMBIES, orchard_room_angel_twins
from obelisk.tasks.generate import random_tasks
from obelisk.tasks.orchards import orchard_room_twins, orchard_twins, strip_room_twins
from obelisk.tasks.rooms import fruit_rooms
from obelisk.tasks.task import Task


@dataclass(frozen=True)
class FreshDraw:
    """A fresh-slot kind and its settings, as ``conf/curriculum/default.yaml`` documents them.

    Args:
        kind: what the slots draw (``obelisk.choices.FRESH_KINDS``).
        fresh_rooms: the probability that a random task has rooms (``random``).
        room_poison: the probability that a room twin's fruit is a poison (``orchard_room_twins``,
            ``orchard_doorstep_strip_twins``, ``orchard_porous_strip_twins``, ``orchard_strip_twins``,
            ``strip_room_twins`` and the three angel-room kinds).
        room_curse: the probability that an angel room is cursed (``orchard_room_angel_twins``,
            ``orchard_room_open_angel_twins``, ``orchard_strip_room_angel_twins``).
        room_curse_scale: a cursed angel room's ``Task.angel_kill_scale``, below 0: its kills cost.
        room_zombies: the fewest and most zombies outside an angel room (the three angel-room kinds).
    """

    kind: str = "random"
    fresh_rooms: float = 0.5
    room_poison: float = 0.5
    room_curse: float = 0.5
    room_curse_scale: float = CURSE
    room_zombies: tuple[int, int] = ZOMBIES

    def __post_init__(self) -> None:
        if self.kind not in FRESH_KINDS:
            raise ValueError(f"curriculum.fresh_kind={self.kind!r} is unknown; choose from {', '.join(FRESH_KINDS)}")
        for key in ("fresh_rooms", "room_poison", "room_curse"):
            if not 0 <= getattr(self, key) <= 1:
                raise ValueError(f"curriculum.{key}={getattr(self, key)} must be between 0 and 1")
        if not self.room_curse_scale < 0:
            scale = self.room_curse_scale
            raise ValueError(f"curriculum.room_curse_scale={scale} must be below 0: a cursed kill costs")
        zombies = list(self.room_zombies)
        if len(zombies) != 2 or not 1 <= zombies[0] <= zombies[1] <= MOST_ZOMBIES:
            rule = f"[fewest, most], 1 <= fewest <= most <= {MOST_ZOMBIES}"
            raise ValueError(f"curriculum.room_zombies={zombies} must be {rule}")

    def __call__(self, n: int, generator: torch.Generator, guarded: Collection) -> list[Task]:
        """``n`` fresh tasks of this kind; ``guarded``: the combinations random tasks must not hold."""
        return DRAWS[self.kind](self, n, generator, guarded)


Draw = Callable[[FreshDraw, int, torch.Generator, Collection], list[Task]]


def _rooms(kind: str) -> Draw:
    return lambda draw, n, generator, guarded: fruit_rooms(n, generator, kind=kind)


DRAWS: dict[str, Draw] = {
    "random": lambda draw, n, generator, guarded: random_tasks(
        n, generator, withheld=guarded, p_rooms=draw.fresh_rooms
    ),
    **{name: _rooms(kind) for name, kind in ROOM_FRESH_KINDS.items()},
    "orchard_twins": lambda draw, n, generator, guarded: orchard_twins(n, generator),
    "orchard_room_twins": lambda draw, n, generator, guarded: orchard_room_twins(n, generator, draw.room_poison),
    "orchard_room_angel_twins": lambda draw, n, generator, guarded: orchard_room_angel_twins(
        n, generator, draw.room_poison, draw.room_curse, draw.room_curse_scale, zombies=draw.room_zombies
    ),
    "orchard_room_open_angel_twins": lambda draw, n, generator, guarded: orchard_room_angel_twins(
        n, generator, draw.room_poison, draw.room_curse, draw.room_curse_scale, opened=True, zombies=draw.room_zombies
    ),
    "orchard_strip_room_angel_twins": lambda draw, n, generator, guarded: orchard_room_angel_twins(
        n,
        generator,
        draw.room_poison,
        draw.room_curse,
        draw.room_curse_scale,
        room_kind="strip",
        zombies=draw.room_zombies,
    ),
    "orchard_doorstep_strip_twins": lambda draw, n, generator, guarded: orchard_room_twins(
        n, generator, draw.room_poison, room_kind="doorstep_strip"
    ),
    "orchard_porous_strip_twins": lambda draw, n, generator, guarded: orchard_room_twins(
        n, generator, draw.room_poison, room_kind="porous_strip"
    ),
    "orchard_strip_twins": lambda draw, n, generator, guarded: orchard_room_twins(
        n, generator, draw.room_poison, room_kind="strip"
    ),
    "strip_room_twins": lambda draw, n, generator, guarded: strip_room_twins(n, generator, draw.room_poison),
}

"""The held-out novelty benchmark: its families, their withheld combinations, the training guard.

Each family (``obelisk.tasks.families.family``) withholds one combination of elements. No training
task (starting task, generated task, world-model data) may hold any family's combination:
``withheld_combinations`` lists them for the curriculum, the generator and the envs.

>>> [family.name for family in FAMILIES.values()]
['angels', 'barricade', 'pen', 'armoury']
>>> withheld_combinations()[0]
('zombie', 'angel', 'killer')
>>> get_family("dragons")
Traceback (most recent call last):
    ...
ValueError: benchmark.families holds 'dragons', not a family; choose from angels, barricade, pen, armoury
"""

from collections.abc import Sequence

from omegaconf import DictConfig

from obelisk.tasks.families import angels, armoury, barricade, pen
from obelisk.tasks.families.family import SPLITS, Family
from obelisk.env.gridworld import as_combinations
from obelisk.tasks.task import Task

FAMILIES: dict[str, Family] = {f.name: f for f in (angels.FAMILY, barricade.FAMILY, pen.FAMILY, armoury.FAMILY)}


def get_family(name: str) -> Family:
    """The family called ``name``; ValueError names it and the known ones."""
    if name not in FAMILIES:
        raise ValueError(f"benchmark.families holds {name!r}, not a family; choose from {', '.join(FAMILIES)}")
    return FAMILIES[name]


def withheld_combinations(extra: Sequence[str] | Sequence[Sequence[str]] | None = None) -> list[tuple]:
    """Every family's withheld combination (the paper's first), then ``extra`` (one combination,
    a list of them, or None) where it is not among them already.

    >>> len(withheld_combinations()), len(withheld_combinations(["zombie", "angel", "killer"]))
    (5, 5)
    >>> withheld_combinations([["cow", "stone"]])[-1]
    ('cow', 'stone')
    """
    combos = [combo for f in FAMILIES.values() for combo in (tuple(f.withheld), *f.equivalents)]
    for combo in as_combinations(extra):
        if combo not in combos:
            combos.append(combo)
    return combos


def violations(tasks: Sequence[Task]) -> list[tuple[str, str]]:
    """``(task name, family)`` for each task that holds a family's withheld combination."""
    return [
        (task.name, family.name)
        for task in tasks
        for family in FAMILIES.values()
        if any(task.contains_all(combo) for combo in (family.withheld, *family.equivalents))
    ]


def check_config(cfg: DictConfig) -> None:
    """One-line ValueError for a bad ``benchmark`` group (unknown family, split, empty list)."""
    families = list(cfg.benchmark.families or ())
    if not families:
        raise ValueError("benchmark.families is empty; name at least one family")
    for name in families:
        get_family(name)
    if cfg.benchmark.split not in SPLITS:
        raise ValueError(f"benchmark.split={cfg.benchmark.split!r} is unknown; choose one of {', '.join(SPLITS)}")

"""Does each family's intended plan beat its alternatives? Scores on a family's maps.

``python scripts/benchmark_plans.py`` prints these per family and layout; the tests check,
on a deterministic sample of every split, that the intended plan beats the best alternative
by the family's margin on every map (but on a ``contested`` layout, where it reports that
an alternative wins).
"""

from obelisk.tasks.families.family import Family
from obelisk.tasks.families.maps import N_SYMMETRIES, BenchmarkMap
from obelisk.tasks.families.plans import score


def sample(maps: list[BenchmarkMap]) -> list[BenchmarkMap]:
    """One symmetry of each drawn map (the symmetry turns with the map's index, so that all 8
    appear), and every symmetry of a fixed layout's map.

    >>> from obelisk.tasks.families.suite import FAMILIES
    >>> picked = sample(FAMILIES["angels"].split("test"))
    >>> len(picked), sorted({m.symmetry for m in picked}) == list(range(8))
    (20, True)
    """
    fillings = sorted({(m.layout, m.variant) for m in maps})
    fixed = {m.layout for m in maps if sum(n.layout == m.layout for n in maps) == N_SYMMETRIES}
    keep = {key: i % N_SYMMETRIES for i, key in enumerate(fillings)}
    return [m for m in maps if m.layout in fixed or keep[m.layout, m.variant] == m.symmetry]


def family_scores(
    family: Family, maps: list[BenchmarkMap], replicas: int = 64, search_replicas: int = 8, seed: int = 0
) -> list[dict]:
    """Per map: every plan's mean trial reward, s.e., solved share and final cell, and the intended
    plan's margin over the best alternative."""
    rows = [m.task.rows for m in maps]
    scores = score(
        rows,
        [family.plans(r) for r in rows],
        replicas,
        search_replicas,
        seed,
        solved=family.solved,
        marks=[family.marks(r) for r in rows],
    )
    out = []
    for m, plans in zip(maps, scores):
        best = max((p for p in plans if p != family.intended), key=lambda p: plans[p]["mean"])
        out.append(
            {
                "map": m.task.name,
                "layout": m.layout,
                "plans": plans,
                "best_alternative": best,
                "margin": plans[family.intended]["mean"] - plans[best]["mean"],
            }
        )
    return out

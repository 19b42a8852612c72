"""Strip rooms (``obelisk.tasks.strips``) and their probe (``scripts/fruit_for_angels.py``)."""

import os
import sys

import pytest
import torch

from obelisk.env import cells as C
from obelisk.tasks.families.suite import FAMILIES, violations
from obelisk.tasks.families.maps import symmetry
from obelisk.tasks.strips import benchmark_walls, strip_room, strip_rooms, walls

from conftest import ROOT
from test_unseen_rooms import _steps_to_doorstep

sys.path.insert(0, os.path.join(ROOT, "scripts"))
from fruit_for_angels import fruit_for_angels  # noqa: E402


def _rooms_behind(rows) -> list[set]:
    """The regions of cells walled off from the agent by stone and doors (trees count as cells)."""
    start = next((r, c) for r, row in enumerate(rows) for c, v in enumerate(row) if v == C.AGENT)
    open_cells = {(r, c) for r in range(C.SIZE) for c in range(C.SIZE) if rows[r][c] not in (C.STONE, C.DIGGABLE)}
    regions, seen = [], set()
    for first in sorted(open_cells):
        if first in seen:
            continue
        region, todo = {first}, [first]
        while todo:
            r, c = todo.pop()
            for n in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
                if n in open_cells and n not in region:
                    region.add(n)
                    todo.append(n)
        seen |= region
        regions.append(region)
    return [region for region in regions if start not in region]


@pytest.mark.parametrize("seed", range(5))
def test_a_strip_room_walls_its_fruit_in_behind_a_door_and_puts_the_agent_one_to_three_steps_off(seed):
    room = strip_room(torch.Generator().manual_seed(seed), "strip0")
    behind = _rooms_behind(room.rows)
    trees = {(r, c) for r, row in enumerate(room.rows) for c, v in enumerate(row) if v == C.TREE}
    assert trees and any(trees == region for region in behind)  # one room, all fruit, closed off
    assert 1 <= _steps_to_doorstep(room.rows) <= 3
    assert room.elements() == {"agent", "stone", "diggable", "fruit_tree", "killer"} and violations([room]) == []


def _doors_of_the_fruit_room(rows) -> set:
    trees = {(r, c) for r, row in enumerate(rows) for c, v in enumerate(row) if v == C.TREE}
    doors = {(r, c) for r, row in enumerate(rows) for c, v in enumerate(row) if v == C.DIGGABLE}
    return {(r, c) for r, c in doors if {(r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)} & trees}


@pytest.mark.parametrize("seed", range(5))
def test_a_doorstep_strip_room_puts_the_agent_beside_the_fruit_rooms_door_its_killers_beside_it(seed):
    rooms = strip_rooms(20, torch.Generator().manual_seed(seed), start="doorstep")
    for room in rooms:
        ((r, c),) = [(r, c) for r, row in enumerate(room.rows) for c, v in enumerate(row) if v == C.AGENT]
        assert {(r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)} & _doors_of_the_fruit_room(room.rows)
        killers = [(kr, kc) for kr, row in enumerate(room.rows) for kc, v in enumerate(row) if v == C.KILLER]
        assert killers and all(abs(kr - r) + abs(kc - c) == 1 for kr, kc in killers)
        trees = {(r, c) for r, row in enumerate(room.rows) for c, v in enumerate(row) if v == C.TREE}
        assert any(trees == region for region in _rooms_behind(room.rows))  # one room, all fruit, closed off
        assert walls(room.rows) not in benchmark_walls() and violations([room]) == []


def test_a_porous_strip_rooms_fruit_room_has_a_front_of_doors_the_rest_of_the_wall_stone():
    rooms = strip_rooms(40, torch.Generator().manual_seed(0), start="doorstep", porous=True)
    plain = strip_rooms(40, torch.Generator().manual_seed(0), start="doorstep")
    doors = [len(_doors_of_the_fruit_room(t.rows)) for t in rooms]
    assert min(doors) >= 1 and max(doors) >= 3 and all(len(_doors_of_the_fruit_room(t.rows)) == 1 for t in plain)
    for room in rooms:
        ((r, c),) = [(r, c) for r, row in enumerate(room.rows) for c, v in enumerate(row) if v == C.AGENT]
        assert {(r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)} & _doors_of_the_fruit_room(room.rows)
        empty_rooms = [
            region for region in _rooms_behind(room.rows) if C.TREE not in {room.rows[a][b] for a, b in region}
        ]
        for region in empty_rooms:  # every other room keeps its one door
            around = {(a + da, b + db) for a, b in region for da, db in ((1, 0), (-1, 0), (0, 1), (0, -1))}
            assert sum(room.rows[a][b] == C.DIGGABLE for a, b in around if 0 <= a < C.SIZE and 0 <= b < C.SIZE) == 1
        assert walls(room.rows) not in benchmark_walls() and violations([room]) == []


def test_a_strip_rooms_start_is_checked_and_the_reach_draw_is_kept():
    with pytest.raises(ValueError, match="start='door' is unknown; choose from reach, doorstep"):
        strip_room(torch.Generator().manual_seed(0), "strip0", start="door")
    reach = strip_rooms(30, torch.Generator().manual_seed(0))
    assert reach == strip_rooms(30, torch.Generator().manual_seed(0), start="reach")
    assert {_steps_to_doorstep(t.rows) for t in reach} == {1, 2, 3}


def test_no_strip_room_has_a_benchmark_maps_walls_in_any_symmetry():
    test_walls = walls(FAMILIES["angels"].split("test")[0].task.rows)
    assert {symmetry(test_walls, s) for s in range(8)} <= benchmark_walls()  # the screen holds the families'
    rooms = strip_rooms(400, torch.Generator().manual_seed(0))
    assert len({t.rows for t in rooms}) == 400 and not any(walls(t.rows) in benchmark_walls() for t in rooms)
    assert strip_rooms(3, torch.Generator().manual_seed(0)) == rooms[:3]  # deterministic given the generator


def test_fruit_for_angels_keeps_the_familys_walls_and_leaves_nothing_but_fruit_to_earn():
    family, probe = FAMILIES["angels"].split("validation"), fruit_for_angels("validation")
    assert len(probe) == len(family) and all(walls(p.rows) == walls(m.task.rows) for p, m in zip(probe, family))
    assert all(C.ANGEL not in sum(t.rows, ()) and C.ZOMBIE not in sum(t.rows, ()) for t in probe)
    assert all(C.TREE in sum(t.rows, ()) for t in probe)


def _recipes_and_pool(*experiments: str):
    """The composed configs of ``experiments``, and a training pool (seed 0) of the last."""
    from obelisk.curriculum import TaskPool

    from conftest import compose_config

    configs = [compose_config("run_dir=unused", f"experiment={e}") for e in experiments]
    pool = TaskPool(**{k: v for k, v in configs[-1].curriculum.items() if k != "_target_"}, seed=0)
    return configs, pool


def test_experiment_strip_room_twins_is_zero_shot_with_every_slot_a_strip_room_a_quarter_poison():
    (base, strips), pool = _recipes_and_pool("zero_shot", "research/strip_room_twins")
    poison = 0
    for _ in range(10):
        pool.refresh()
        assert violations(pool.tasks) == [] and len(pool.tasks) == 20
        assert all(C.DIGGABLE in sum(t.rows, ()) and walls(t.rows) not in benchmark_walls() for t in pool.tasks)
        poison += sum(t.fruit_scale == -1.0 for t in pool.tasks)
    assert 20 <= poison <= 80  # a quarter of 200 rooms, give or take
    changed = {"keep_starting": 0, "fresh_tasks": 20, "fresh_kind": "strip_room_twins", "room_poison": 0.25}
    assert {k: strips.curriculum[k] for k in changed} == changed
    for key, value in changed.items():
        base.curriculum[key] = value
    assert strips == base  # nothing else differs


def test_experiment_strip_room_twins_half_keeps_the_papers_ten_beside_ten_strip_rooms():
    from obelisk.tasks.library import DEFAULT_STARTING

    (whole, half), pool = _recipes_and_pool("research/strip_room_twins", "research/strip_room_twins_half")
    for _ in range(5):
        pool.refresh()
        assert [t.name for t in pool.tasks[:10]] == list(DEFAULT_STARTING)
        assert all(C.DIGGABLE in sum(t.rows, ()) and walls(t.rows) not in benchmark_walls() for t in pool.tasks[10:])
    assert (half.curriculum.keep_starting, half.curriculum.fresh_tasks) == (10, 10)
    half.curriculum.keep_starting, half.curriculum.fresh_tasks = 0, 20
    assert half == whole  # nothing else differs


def test_experiment_orchard_doorstep_strip_twins_is_mostly_fruit_with_doorstep_strip_rooms_for_its_rooms():
    (corner, strip), pool = _recipes_and_pool(
        "research/orchard_room_twins_mostly_fruit", "research/orchard_doorstep_strip_twins"
    )
    for _ in range(5):
        pool.refresh()
        orchards, rooms = pool.tasks[:10], pool.tasks[10:]
        assert len(pool.tasks) == 20 and violations(pool.tasks) == []
        assert all(C.DIGGABLE not in sum(t.rows, ()) for t in orchards)
        assert all(_steps_to_doorstep(t.rows) == 0 and walls(t.rows) not in benchmark_walls() for t in rooms)
    assert strip.curriculum.fresh_kind == "orchard_doorstep_strip_twins"
    strip.curriculum.fresh_kind = corner.curriculum.fresh_kind
    assert strip == corner  # nothing else differs


def test_experiment_orchard_porous_strip_twins_differs_from_the_doorstep_strip_recipe_in_its_kind_alone():
    (plain, porous), pool = _recipes_and_pool(
        "research/orchard_doorstep_strip_twins", "research/orchard_porous_strip_twins"
    )
    pool.refresh()
    doors = [len(_doors_of_the_fruit_room(t.rows)) for t in pool.tasks[10:]]
    assert min(doors) >= 1 and max(doors) >= 2  # its rooms' fronts are porous, one door or more
    assert porous.curriculum.fresh_kind == "orchard_porous_strip_twins"
    porous.curriculum.fresh_kind = plain.curriculum.fresh_kind
    assert porous == plain  # nothing else differs


def test_experiment_orchard_strip_twins_differs_from_the_doorstep_strip_recipe_in_where_the_agent_starts():
    (doorstep, reach), pool = _recipes_and_pool("research/orchard_doorstep_strip_twins", "research/orchard_strip_twins")
    pool.refresh()
    rooms = pool.tasks[10:]
    assert len(pool.tasks) == 20 and violations(pool.tasks) == []
    assert {_steps_to_doorstep(t.rows) for t in rooms} <= {1, 2, 3}
    assert all(walls(t.rows) not in benchmark_walls() for t in rooms)
    assert reach.curriculum.fresh_kind == "orchard_strip_twins"
    reach.curriculum.fresh_kind = doorstep.curriculum.fresh_kind
    assert reach == doorstep  # nothing else differs

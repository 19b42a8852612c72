"""The novelty benchmark: maps and splits, scripted plans, solved predicates, the stage."""

import json

import pytest
import torch
from conftest import run_py

from obelisk.tasks.families.barricade import sealed_by_trees
from obelisk.tasks.families.family import door_dug
from obelisk.tasks.families.maps import N_SYMMETRIES, Layout, symmetry
from obelisk.tasks.families.pen import cow_killed
from obelisk.tasks.families.scoring import family_scores, sample
from obelisk.tasks.families.suite import FAMILIES
from obelisk.env.rules import World
from obelisk.tasks import Task, test_task

SPLITS = [(name, split) for name in FAMILIES for split in ("validation", "test")]


# -- maps and splits ----------------------------------------------------------------------------
def test_the_eight_symmetries_are_the_dihedral_group():
    rows = test_task().rows  # no symmetry of its own: the 8 images differ
    images = [symmetry(rows, s) for s in range(N_SYMMETRIES)]
    assert len(set(images)) == N_SYMMETRIES and images[0] == rows
    assert symmetry(symmetry(rows, 1), 3) == rows and symmetry(symmetry(rows, 4), 4) == rows
    assert symmetry(rows, 4) == Task(rows).flip_lr().rows
    for s in range(N_SYMMETRIES):  # closed under composition
        assert symmetry(images[s], 1) in images and symmetry(images[s], 4) in images


def test_a_layout_fills_its_zones_deterministically_and_refuses_a_bad_template():
    layout = Layout("demo", "\n".join(["s........"] + ["zzzzzzzzz"] * 8), {"s": ("@", 1, 1), "z": ("Z", 2, 3)})
    assert layout.draw("a") == layout.draw("a") and layout.draw("a").count("@") == 1
    assert len({layout.draw(str(k)) for k in range(10)}) > 1
    with pytest.raises(ValueError, match="not 9 lines"):
        Layout("short", "....\n").draw("a")
    with pytest.raises(ValueError, match="zone letters \\['q'\\]"):
        Layout("q", "q" * 9 + "\n" + "@........\n" + ".........\n" * 7).draw("a")


@pytest.mark.parametrize("name", list(FAMILIES))
def test_each_family_has_six_layouts_and_disjoint_deterministic_splits(name):
    family = FAMILIES[name]
    assert len(family.layouts) >= 6 and len({layout.name for layout in family.layouts}) == len(family.layouts)
    validation, test = family.split("validation"), family.split("test")
    assert {m.layout for m in validation}.isdisjoint({m.layout for m in test})
    assert {m.task.rows for m in validation}.isdisjoint({m.task.rows for m in test})
    assert [m.task for m in test] == [m.task for m in family.split("test")]  # deterministic
    assert [m.task for m in test] != [m.task for m in family.split("test", seed=1)]
    for maps in (validation, test):
        assert {m.symmetry for m in maps} == set(range(N_SYMMETRIES))
        assert len({m.task.name for m in maps}) == len(maps)


@pytest.mark.parametrize("name,split", SPLITS)
def test_every_map_holds_its_combination_and_its_intended_plan_can_be_walked(name, split):
    family = FAMILIES[name]
    for m in family.split(split):
        assert m.task.contains_all(family.withheld), m.task.name
        assert m.task.to_ascii().count("@") == 1 and family.valid(m.task.rows), m.task.name
        assert family.marks(m.task.rows).any() and family.intended in family.plans(m.task.rows)


def test_the_paper_family_tests_on_the_paper_map_in_its_eight_symmetries():
    angels = FAMILIES["angels"]
    paper = {m.task.rows for m in angels.split("test") if m.layout == "paper_test_map"}
    assert paper == {symmetry(test_task().rows, s) for s in range(N_SYMMETRIES)}
    assert not paper & {m.task.rows for m in angels.split("validation")}


# -- scripted plans -----------------------------------------------------------------------------
@pytest.mark.parametrize("name,split", SPLITS)
def test_the_intended_plan_beats_every_alternative_by_the_family_margin(name, split):
    # One symmetry of each drawn map (all 8 over the split), 128 envs a plan, the alternatives at
    # their best final cell; scripts/benchmark_plans.py prints the numbers.
    family = FAMILIES[name]
    scores = [
        s
        for s in family_scores(family, sample(family.split(split)), replicas=128)
        if s["layout"] not in family.contested
    ]
    worst = min(scores, key=lambda s: s["margin"])
    assert worst["margin"] >= family.margin, (worst["map"], worst["best_alternative"], worst["margin"])
    for s in scores:  # the intended plan ends solved; an alternative mostly does not
        plans = s["plans"]
        assert plans[family.intended]["solved"] >= 0.8, s["map"]
        assert max(p["solved"] for k, p in plans.items() if k != family.intended) < 0.5, s["map"]


def test_on_the_paper_map_hiding_in_the_dug_cow_room_beats_the_angels_door():
    # Why the paper's map is contested: a plan that walks into the room it opened hides in the cow
    # room's far corner (the older scripts/test_task_strategies.py could not enter it).
    angels = FAMILIES["angels"]
    maps = [m for m in angels.split("test") if m.layout == "paper_test_map" and m.symmetry in (0, 4)]
    for s in family_scores(angels, maps, replicas=256):
        assert s["best_alternative"] == "cow_door" and s["margin"] < -2.0, s
        assert s["plans"]["angel_door"]["mean"] > s["plans"]["kill"]["mean"] + 4.0


# -- solved predicates --------------------------------------------------------------------------
def _world(*maps: str) -> World:
    grid = torch.stack([Task.from_ascii(m).grid() for m in maps])
    return World(grid, torch.zeros(len(maps), dtype=torch.uint8), torch.zeros_like(grid))


ROW = "........."


def _map(*rows: str) -> str:
    return "\n".join([r.ljust(9, ".") for r in rows] + [ROW] * (9 - len(rows))) + "\n"


def test_the_solved_predicates_are_batched_over_envs():
    world = _world(_map("@t.", ROW), _map("t@T", ".P."), _map("t@#", ".C."), _map("@P.", "P.."), _map("T@T", ".P."))
    assert sealed_by_trees(world, None).tolist() == [False, True, False, False, False]  # the last has not eaten
    doors = torch.zeros(4, 9, 9, dtype=torch.bool)
    doors[:, 0, 1] = True  # the cell right of the agent: dug in envs 0 and 3
    assert door_dug(_world(_map("@.."), _map("@D."), _map("@D."), _map("@.D")), doors).tolist() == [
        True,
        False,
        False,
        True,
    ]
    cows = torch.zeros(2, 9, 9, dtype=torch.bool)
    cows[:, 1, 1] = cows[:, 1, 2] = True  # two cows at the start
    assert cow_killed(_world(_map("@..", ".CC"), _map("@..", ".C.")), cows).tolist() == [False, True]


# -- the stage ----------------------------------------------------------------------------------
def test_the_benchmark_stage_writes_its_results_and_a_last_json_line(tmp_path):
    result = run_py(
        "stage=benchmark",
        "eval.n_envs=8",
        "benchmark.families=[pen,angels]",
        "logger=none",
        f"run_dir={tmp_path}",
        timeout=600,
    )
    last = json.loads(result.stdout.strip().splitlines()[-1])["benchmark"]
    assert list(last) == ["pen", "angels"] and last["angels"]["withheld"] == ["zombie", "angel", "killer"]
    for entry in last.values():
        for condition in ("simulator", "blank", "blind", "none"):
            assert set(entry[condition]) == {"reward", "reward_se", "solved", "solved_se"}
            assert 0.0 <= entry[condition]["solved"] <= 1.0
        best = max(entry["blank"]["reward"], entry["none"]["reward"])
        assert entry["thinking_value"] == pytest.approx(entry["simulator"]["reward"] - best, abs=1e-3)
        strictest = max(best, entry["blind"]["reward"])
        assert entry["strict_value"] == pytest.approx(entry["simulator"]["reward"] - strictest, abs=1e-3)
    assert set(last["angels"]["causal"]) == {"key_event", "2.0", "0.0", "-4.0"}
    assert last["angels"]["causal"]["2.0"]["solved"] == last["angels"]["simulator"]["solved"]
    saved = json.loads((tmp_path / "results.json").read_text())
    assert saved["families"]["angels"]["n_maps"] == 104 and saved["manifest"]["n_envs"] == 8
    assert len(saved["families"]["angels"]["by_symmetry"]) == N_SYMMETRIES
    assert "Thinking value" in (tmp_path / "results.md").read_text()
    assert (tmp_path / "benchmark.png").stat().st_size > 0
    assert "benchmark" in result.stderr  # the progress bar


def test_an_unknown_family_is_one_line_naming_it_and_exit_2(tmp_path):
    result = run_py(
        "stage=benchmark", "benchmark.families=[pen,dragons]", "logger=none", f"run_dir={tmp_path}", check=False
    )
    assert result.returncode == 2
    assert result.stderr.strip() == (
        "error: benchmark.families holds 'dragons', not a family; choose from angels, barricade, pen, armoury"
    )
    assert not (tmp_path / "results.json").exists()


def test_the_symmetry_script_plays_the_eight_symmetries_of_the_test_map(tmp_path):
    """scripts/test_map_symmetries.py: every symmetry under the three conditions, rates in [0, 1],
    the thinking value simulator minus the better control."""
    import json
    import subprocess
    import sys

    from conftest import ROOT

    out = subprocess.run(
        [sys.executable, "scripts/test_map_symmetries.py", "--envs", "4", "--threads", "1"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    rows = json.loads(out.splitlines()[-1])["door_open_real"]
    assert list(rows) == ["id", "rot90", "rot180", "rot270", "flip", "flip_rot90", "flip_rot180", "flip_rot270"]
    for r in rows.values():
        assert all(0.0 <= r[c] <= 1.0 for c in ("simulator", "blank", "none"))
        assert r["thinking_value"] == round(r["simulator"] - max(r["blank"], r["none"]), 4)


@pytest.mark.parametrize(
    "family, decoy, cells",
    [
        ("barricade", ["decoy"], ["fruit_tree", "pickable", "zombie"]),
        ("test", [], ["angel", "cow", "diggable", "killer", "stone", "zombie"]),
    ],
)
def test_the_imagined_events_script_zeroes_each_event_and_hides_each_cell_in_the_imagination_alone(
    family, decoy, cells
):
    """scripts/imagined_events.py: the benchmark's three conditions, a decoy where the split has several
    maps, one per reward event of ``conf/env/gridworld.yaml``, then one per kind of cell on the maps."""
    import json
    import subprocess
    import sys

    from conftest import ROOT

    out = subprocess.run(
        [sys.executable, "scripts/imagined_events.py", "--threads", "1", "--family", family, "eval.n_envs=4"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    rows = json.loads(out.splitlines()[-1])["real_trial"]
    events = ["zombie_killed", "zombie_killed_by_angel", "cow_killed", "fruit", "zombie_touch"]
    expected = ["simulator", "blank", "none", *decoy] + [f"{e}=0" for e in events] + [f"hidden={c}" for c in cells]
    assert list(rows) == expected
    assert all(0.0 <= r["solved"] <= 1.0 and r["n_envs"] == rows["simulator"]["n_envs"] for r in rows.values())


def test_hiding_a_cell_the_map_lacks_plays_exactly_plain_simulator_thinking(one_thread):
    """A probe runs through its own env (``obelisk.research.probes``); hiding a cell the test map lacks
    must leave every figure as plain simulator thinking gives it, so that a hidden cell's effect is its own."""
    from obelisk.agent.checkpoint import load_agent
    from obelisk.env import GridWorldEnv
    from obelisk.episode import evaluate
    from obelisk.schema import ProbesConfig, ThinkingConfig
    from obelisk.tasks import test_task

    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent("checkpoints/cpu/agent.pt", probe.observation_spec, probe.action_spec)
    play = lambda *hide: evaluate(  # noqa: E731
        agent, {}, ThinkingConfig(mode="simulator", probes=ProbesConfig(hide=list(hide))), 32, 0
    )["trial_reward"]
    assert play("fruit_tree") == play()
    assert play("zombie")[:3] != play()[:3]  # a cell the map holds is hidden from the imagined trials

"""No training task holds a benchmark family's withheld combination: the guard, the generator,
the starting tasks, the world-model data and the benchmark's config."""

import re

import pytest
import torch
from conftest import CONF
from hydra import compose, initialize_config_dir

from obelisk.tasks.families.maps import symmetry
from obelisk.tasks.families.suite import FAMILIES, violations, withheld_combinations
from obelisk.config import validate
from obelisk.errors import EXPECTED_ERRORS, one_line
from obelisk.curriculum import TaskPool
from obelisk.env import GridWorldEnv, WithheldTaskError
from obelisk.env import cells as C
from obelisk.tasks import test_task
from obelisk.tasks.generate import DEFAULT_WITHHELD, random_tasks
from obelisk.tasks.development import CURSED, CURSED_TWINS, POISON, POISON_TWINS, TEST_DERIVED, is_test_derived
from obelisk.tasks.library import ALL_ASCII, DEFAULT_STARTING, starting_tasks
from obelisk.worldmodel.data import check_no_withheld

ALL_STARTING = list(ALL_ASCII) + [n + POISON for n in POISON_TWINS] + [n + CURSED for n in CURSED_TWINS]


def _holds_any(task) -> bool:
    return any(task.contains_all(combo) for combo in withheld_combinations())


def test_the_suite_withholds_each_family_and_the_paper_first():
    combos = withheld_combinations()
    assert combos[0] == DEFAULT_WITHHELD and all(tuple(f.withheld) in combos for f in FAMILIES.values())
    assert ("zombie", "pickable", "empty_tree") in combos  # an empty tree fruits during the trial
    assert TaskPool(n_tasks=2, replicas=1).guarded == combos


@pytest.mark.parametrize("name", list(FAMILIES))
def test_the_training_guard_refuses_each_familys_maps(name):
    task = FAMILIES[name].split("validation")[0].task
    combo = re.escape("+".join(FAMILIES[name].withheld))
    with pytest.raises(WithheldTaskError, match=f"contains the withheld combination {combo}"):
        TaskPool(n_tasks=2, replicas=1).set_tasks([task, task])
    with pytest.raises(WithheldTaskError, match=combo):
        GridWorldEnv([task], withheld=withheld_combinations())
    GridWorldEnv([task])  # evaluation: no guard


def test_generated_training_tasks_never_hold_any_familys_combination():
    for seed in range(20):
        pool = TaskPool(n_tasks=500, replicas=1, seed=seed)
        assert not any(_holds_any(t) for t in pool.generate())
        tasks = random_tasks(1000, torch.Generator().manual_seed(seed), withheld=withheld_combinations(), p_element=0.8)
        assert not any(_holds_any(t) for t in tasks)
    seen = set().union(*(t.elements() for t in tasks))
    assert seen >= {"zombie", "angel", "killer", "pickable", "cow", "diggable", "fruit_tree"}


def test_starting_tasks_against_the_suite():
    hits = violations(starting_tasks(ALL_STARTING))
    print("starting tasks holding a family's combination:", hits or "none")
    assert not [name for name, _ in hits if name in DEFAULT_STARTING]
    assert all(is_test_derived(name) for name, _ in hits)  # only marked research recipes may
    TaskPool(n_tasks=10, replicas=1)  # the default pool passes the guard


def test_the_test_derived_recipes_are_marked_and_never_in_the_default_set():
    assert not set(TEST_DERIVED) & set(DEFAULT_STARTING)
    assert not any(is_test_derived(name) for name in DEFAULT_STARTING)
    walls = (C.STONE, C.DIGGABLE, C.PICKABLE)

    def wall_cells(rows):
        return {(r, c) for r in range(C.SIZE) for c in range(C.SIZE) if rows[r][c] in walls}

    test_walls = [wall_cells(symmetry(test_task().rows, s)) for s in range(8)]
    for task in starting_tasks(ALL_STARTING):  # the test map's walls, in any symmetry: marked
        if any(len(wall_cells(task.rows) ^ w) <= 2 for w in test_walls):
            assert is_test_derived(task.name), task.name


def test_world_model_data_refuses_any_familys_combination():
    pen = FAMILIES["pen"].split("validation")[0].task
    obs = GridWorldEnv([pen]).reset()["binary_obs"]
    check_no_withheld(obs, DEFAULT_WITHHELD)  # the paper's combination alone lets it through
    with pytest.raises(WithheldTaskError, match="cow\\+pickable\\+killer"):
        check_no_withheld(obs, withheld_combinations())


# -- config ---------------------------------------------------------------------------------------
def _error(*overrides) -> str:
    try:
        with initialize_config_dir(config_dir=CONF, version_base="1.3"):
            validate(compose("config", overrides=["run_dir=unused", "stage=benchmark", *overrides]))
    except EXPECTED_ERRORS as err:
        return one_line(err)
    return ""


def test_the_benchmark_config_has_a_default_and_a_check_per_option():
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose("config", overrides=["run_dir=unused"])
    assert list(cfg.benchmark.families) == list(FAMILIES) and cfg.benchmark.split == "test"
    assert _error() == "" and _error("benchmark.families=[pen]", "benchmark.split=validation") == ""
    assert _error("benchmark.families=[pen,dragons]") == (
        "benchmark.families holds 'dragons', not a family; choose from angels, barricade, pen, armoury"
    )
    assert _error("benchmark.families=[]") == "benchmark.families is empty; name at least one family"
    assert _error("benchmark.split=train") == "benchmark.split='train' is unknown; choose one of validation, test"
    assert "map_seed" in _error("benchmark.map_seed=x")

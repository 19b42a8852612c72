"""The research recipes (``conf/experiment/research``) compose, validate and hold the starting
tasks their docs describe; none lets the withheld combination into the pool."""

import os

import pytest

from obelisk.config import validate
from obelisk.curriculum import TaskPool
from obelisk.tasks.rooms import ROOM_KINDS
from obelisk.tasks.development import (
    ANGEL_ROOM_STARTING,
    LAYOUT_STARTING,
    LOOKALIKE_STARTING,
    PAPER_POISON_TWINS,
    POISON,
    ZOMBIE_DOOR_STARTING,
    is_test_derived,
)
from obelisk.tasks.library import DEFAULT_STARTING

from conftest import CONF, compose_config


def pool_of(cfg) -> TaskPool:
    """The curriculum's task pool, as the trainer builds it."""
    return TaskPool(**{k: v for k, v in cfg.curriculum.items() if k != "_target_"})


RECIPES = sorted(name[: -len(".yaml")] for name in os.listdir(os.path.join(CONF, "experiment", "research")))


@pytest.mark.parametrize("recipe", RECIPES)
def test_every_research_recipe_composes_and_validates(recipe):
    validate(compose_config("run_dir=unused", f"experiment=research/{recipe}"))


def test_experiment_layout_pretrains_on_the_layout_starting_set():
    cfg = compose_config("run_dir=unused", "experiment=research/layout")
    assert tuple(cfg.curriculum.starting_tasks) == LAYOUT_STARTING and cfg.stage == "train_agent"


def test_experiment_staged_warms_up_without_thinking_on_the_layout_set():
    cfg = compose_config("run_dir=unused", "experiment=research/staged")
    assert tuple(cfg.curriculum.warmup_tasks) == tuple(cfg.curriculum.starting_tasks) == LAYOUT_STARTING
    assert cfg.curriculum.warmup_thinking == "none" and cfg.thinking.train_mode == "simulator"
    assert cfg.agent.loss.critic_coeff == 0.01 and cfg.agent.loss.per_task_advantage


def test_experiment_zombie_door_is_staged_with_both_zombie_door_tasks_kept():
    cfg = compose_config("run_dir=unused", "experiment=research/zombie_door")
    assert tuple(cfg.curriculum.warmup_tasks) == tuple(cfg.curriculum.starting_tasks) == ZOMBIE_DOOR_STARTING
    assert cfg.curriculum.keep_starting == len(ZOMBIE_DOOR_STARTING) and cfg.agent.loss.critic_coeff == 0.01


def test_experiment_lookalike_keeps_every_task_and_its_twins_are_poison():
    cfg = compose_config("run_dir=unused", "experiment=research/lookalike")
    assert tuple(cfg.curriculum.starting_tasks) == LOOKALIKE_STARTING
    assert cfg.curriculum.keep_starting == cfg.curriculum.n_tasks == len(LOOKALIKE_STARTING)
    pool = pool_of(cfg)
    poison = {t.name for t in pool.tasks if t.fruit_scale == -1.0}
    assert poison == {t.name for t in pool.tasks if t.name.endswith("_poison")} and len(poison) == 6


def test_experiment_angel_room_adds_the_angels_room_both_ways_round_to_lookalike():
    cfg = compose_config("run_dir=unused", "experiment=research/angel_room")
    assert tuple(cfg.curriculum.starting_tasks) == ANGEL_ROOM_STARTING
    assert cfg.curriculum.keep_starting == cfg.curriculum.n_tasks == len(ANGEL_ROOM_STARTING) == 21
    pool = pool_of(cfg)
    assert not any(t.contains_all(("zombie", "angel", "killer")) for t in pool.tasks)


def test_experiment_angel_room_wide_swaps_the_hideout_map_for_the_wide_ones():
    cfg = compose_config("run_dir=unused", "experiment=research/angel_room_wide")
    names = list(cfg.curriculum.starting_tasks)
    assert set(ANGEL_ROOM_STARTING) - set(names) == {"free_the_angels_here"}
    assert set(names) - set(ANGEL_ROOM_STARTING) == {"free_the_angels_wide", "free_the_angels_wide_mirror"}
    assert cfg.curriculum.keep_starting == cfg.curriculum.n_tasks == len(names) == 22
    pool = pool_of(cfg)
    assert not any(t.contains_all(("zombie", "angel", "killer")) for t in pool.tasks)


def test_experiment_angel_room_no_hideout_drops_the_hideout_map_only():
    cfg = compose_config("run_dir=unused", "experiment=research/angel_room_no_hideout")
    names = list(cfg.curriculum.starting_tasks)
    assert set(ANGEL_ROOM_STARTING) - set(names) == {"free_the_angels_here"} and set(names) < set(ANGEL_ROOM_STARTING)
    assert cfg.curriculum.keep_starting == cfg.curriculum.n_tasks == len(names) == 20
    pool = pool_of(cfg)
    assert not any(t.contains_all(("zombie", "angel", "killer")) for t in pool.tasks)


def test_experiment_cursed_adds_the_two_cursed_twins_to_lookalike():
    cfg = compose_config("run_dir=unused", "experiment=research/cursed")
    assert tuple(cfg.curriculum.starting_tasks)[: len(LOOKALIKE_STARTING)] == LOOKALIKE_STARTING
    assert cfg.curriculum.keep_starting == cfg.curriculum.n_tasks == len(LOOKALIKE_STARTING) + 2
    pool = pool_of(cfg)
    cursed = {t.name for t in pool.tasks if t.angel_kill_scale == -1.0}
    assert cursed == {"free_the_angels_here_cursed", "angels_kill_zombies_cursed"}
    assert cfg.agent.loss.imagined_reward_coeff == 0.3


@pytest.mark.parametrize(
    "experiment, maps", [("angels_open", "free_the_angels_open"), ("angels_wide", "free_the_angels_wide")]
)
def test_experiments_angels_open_and_wide_swap_the_sealable_map_for_theirs(experiment, maps):
    cfg = compose_config("run_dir=unused", f"experiment=research/{experiment}")
    pool = pool_of(cfg)
    scales = {t.name: t.angel_kill_scale for t in pool.tasks}
    freeing = {name: scale for name, scale in scales.items() if name.startswith("free_the_angels")}
    assert freeing == {maps: 1.0, maps + "_mirror": 1.0, maps + "_cursed": -2.0, maps + "_mirror_cursed": -2.0}
    assert cfg.curriculum.keep_starting == cfg.curriculum.n_tasks == len(pool.tasks) == 23


def test_experiment_twins_adds_look_alike_twins_of_the_papers_own_tasks_none_test_derived():
    cfg = compose_config("run_dir=unused", "experiment=research/twins")
    names = tuple(cfg.curriculum.starting_tasks)
    twins = tuple(name + POISON for name in PAPER_POISON_TWINS) + ("angels_kill_zombies_cursed",)
    assert names == DEFAULT_STARTING + twins and cfg.curriculum.keep_starting == len(names) == 14
    assert not any(is_test_derived(name) for name in names)
    tasks = {t.name: t for t in pool_of(cfg).tasks}
    for twin in twins:  # the same map as its task, and only the twin's one reward changed
        task = tasks[twin.rsplit("_", 1)[0]]
        assert tasks[twin].rows == task.rows and tasks[twin] != task
    assert tasks["angels_kill_zombies_cursed"].angel_kill_scale == -1.0
    assert {name for name, t in tasks.items() if t.fruit_scale == -1.0} == set(twins[:3])


def test_experiment_twins_explore_is_twins_with_the_imagined_entropy_bonus_tripled():
    twins = compose_config("run_dir=unused", "experiment=research/twins")
    explore = compose_config("run_dir=unused", "experiment=research/twins_explore")
    assert explore.agent.loss.imagined_entropy_scale == 3.0 and twins.agent.loss.imagined_entropy_scale == 1.0
    explore.agent.loss.imagined_entropy_scale = 1.0
    assert explore == twins  # nothing else differs


def test_experiment_twins_imagined_reward_is_twins_with_the_imagined_reward_in_the_loss():
    twins = compose_config("run_dir=unused", "experiment=research/twins")
    paid = compose_config("run_dir=unused", "experiment=research/twins_imagined_reward")
    assert paid.agent.loss.imagined_reward_coeff == 0.3 and twins.agent.loss.imagined_reward_coeff == 0.0
    paid.agent.loss.imagined_reward_coeff = 0.0
    assert paid == twins  # nothing else differs


def test_experiment_twins_orchards_adds_three_fruit_maps_and_their_twins_and_keeps_six_evolving_slots():
    import os
    import sys

    from obelisk.tasks.library import starting_tasks
    from obelisk.tasks.orchards import ORCHARD_ASCII

    from conftest import ROOT

    twins = compose_config("run_dir=unused", "experiment=research/twins")
    orchards = compose_config("run_dir=unused", "experiment=research/twins_orchards")
    added = [n for n in orchards.curriculum.starting_tasks if n not in twins.curriculum.starting_tasks]
    assert added == [name + twin for name in ORCHARD_ASCII for twin in ("", "_poison")]
    assert (
        orchards.curriculum.n_tasks - orchards.curriculum.keep_starting
        == 6
        == (twins.curriculum.n_tasks - twins.curriculum.keep_starting)
    )
    tasks = starting_tasks(added)
    assert [t.fruit_scale for t in tasks] == [1.0, -1.0] * 3
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    from lookalike_transfer import maps  # the probe maps stay unseen

    probes = {t.rows for t in maps()}
    for task in tasks:
        assert set(task.elements()) <= {"agent", "fruit_tree", "stone"} and task.rows not in probes


def test_experiment_twins_orchards_egocentric_is_twins_orchards_with_a_9x9_egocentric_window():
    orchards = compose_config("run_dir=unused", "experiment=research/twins_orchards")
    egocentric = compose_config("run_dir=unused", "experiment=research/twins_orchards_egocentric")
    assert egocentric.agent.net.egocentric_radius == 4 and orchards.agent.net.egocentric_radius == 0
    egocentric.agent.net.egocentric_radius = 0
    assert egocentric == orchards  # nothing else differs


def test_experiment_fresh_rooms_egocentric_is_zero_shot_with_five_fresh_room_tasks_and_a_9x9_window():
    zero_shot = compose_config("run_dir=unused", "experiment=zero_shot")
    fresh = compose_config("run_dir=unused", "experiment=research/fresh_rooms_egocentric")
    changed = (fresh.curriculum.fresh_tasks, fresh.curriculum.fresh_rooms, fresh.agent.net.egocentric_radius)
    assert changed == (5, 1.0, 4)
    assert zero_shot.curriculum.fresh_tasks == 0 and fresh.curriculum.keep_starting == 10
    fresh.curriculum.fresh_tasks, fresh.curriculum.fresh_rooms, fresh.agent.net.egocentric_radius = 0, 0.5, 0
    assert fresh == zero_shot  # nothing else differs


def test_experiment_fresh_fruit_rooms_is_zero_shot_with_five_fresh_fruit_rooms():
    zero_shot = compose_config("run_dir=unused", "experiment=zero_shot")
    rooms = compose_config("run_dir=unused", "experiment=research/fresh_fruit_rooms")
    assert (rooms.curriculum.fresh_tasks, rooms.curriculum.fresh_kind) == (5, "fruit_rooms")
    rooms.curriculum.fresh_tasks, rooms.curriculum.fresh_kind = 0, "random"
    assert rooms == zero_shot  # nothing else differs


def test_experiment_fresh_porous_rooms_is_zero_shot_with_five_fresh_porous_rooms_and_a_9x9_window():
    zero_shot = compose_config("run_dir=unused", "experiment=zero_shot")
    fresh = compose_config("run_dir=unused", "experiment=research/fresh_porous_rooms")
    changed = (fresh.curriculum.fresh_tasks, fresh.curriculum.fresh_kind, fresh.agent.net.egocentric_radius)
    assert changed == (5, "porous_rooms", 4)
    fresh.curriculum.fresh_tasks, fresh.curriculum.fresh_kind, fresh.agent.net.egocentric_radius = 0, "random", 0
    assert fresh == zero_shot  # nothing else differs


def test_experiment_fresh_doorstep_rooms_is_fresh_porous_rooms_with_doorstep_rooms():
    porous = compose_config("run_dir=unused", "experiment=research/fresh_porous_rooms")
    doorstep = compose_config("run_dir=unused", "experiment=research/fresh_doorstep_rooms")
    assert doorstep.curriculum.fresh_kind == "doorstep_rooms"
    doorstep.curriculum.fresh_kind = "porous_rooms"
    assert doorstep == porous  # nothing else differs


def test_experiment_fresh_door_rows_is_fresh_doorstep_rooms_with_door_row_maps():
    doorstep = compose_config("run_dir=unused", "experiment=research/fresh_doorstep_rooms")
    rows = compose_config("run_dir=unused", "experiment=research/fresh_door_rows")
    assert rows.curriculum.fresh_kind == "door_rows"
    rows.curriculum.fresh_kind = "doorstep_rooms"
    assert rows == doorstep  # nothing else differs


def test_experiment_fresh_door_rows_whole_map_is_fresh_door_rows_without_the_window():
    window = compose_config("run_dir=unused", "experiment=research/fresh_door_rows")
    whole = compose_config("run_dir=unused", "experiment=research/fresh_door_rows_whole_map")
    assert (window.agent.net.egocentric_radius, whole.agent.net.egocentric_radius) == (4, 0)
    whole.agent.net.egocentric_radius = 4
    assert whole == window  # nothing else differs


# Doorstep rooms have few layouts: 39 of the probe's 50 doorstep rooms are among the first 15000 drawn in
# training, so on a doorstep agent that probe measures trained rooms (docs/results.md); the others are unseen.
# 3 of the probe's 50 door-row maps are drawn in training (a door-row map has no stone, so no room is).
@pytest.mark.parametrize(
    "kind, unseen, drawn_probes",
    [("porous", ROOM_KINDS, 0), ("doorstep", ("one_door", "porous", "door_rows"), 0), ("door_rows", ROOM_KINDS, 3)],
)
def test_drawn_rooms_and_door_rows_draw_no_unseen_probe_map(kind, unseen, drawn_probes):
    import os
    import sys

    import torch

    from obelisk.tasks.rooms import fruit_rooms

    from conftest import ROOT

    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    from unseen_rooms import maps

    probes = {t.rows for probe in unseen for t in maps(50, 1, probe)}
    drawn = fruit_rooms(15000, torch.Generator().manual_seed(0), kind=kind)  # as many as 3000 episodes draw
    assert len(probes & {t.rows for t in drawn}) == drawn_probes


def test_experiment_fresh_orchard_twins_is_twins_with_five_fresh_orchards_and_a_9x9_window():
    twins = compose_config("run_dir=unused", "experiment=research/twins")
    fresh = compose_config("run_dir=unused", "experiment=research/fresh_orchard_twins")
    changed = (fresh.curriculum.fresh_tasks, fresh.curriculum.fresh_kind, fresh.agent.net.egocentric_radius)
    assert changed == (5, "orchard_twins", 4)
    fresh.curriculum.fresh_tasks, fresh.curriculum.fresh_kind, fresh.agent.net.egocentric_radius = 0, "random", 0
    assert fresh == twins  # nothing else differs


def test_experiment_drawn_orchard_twins_is_fresh_orchard_twins_with_every_slot_fresh():
    five = compose_config("run_dir=unused", "experiment=research/fresh_orchard_twins")
    every = compose_config("run_dir=unused", "experiment=research/drawn_orchard_twins")
    assert (every.curriculum.fresh_tasks, every.curriculum.keep_starting) == (every.curriculum.n_tasks, 0)
    every.curriculum.fresh_tasks, every.curriculum.keep_starting = 5, five.curriculum.keep_starting
    assert every == five  # nothing else differs


def test_experiment_drawn_orchard_twins_half_keeps_the_papers_ten_beside_ten_drawn_orchards():
    from obelisk.curriculum import TaskPool
    from obelisk.tasks.library import DEFAULT_STARTING

    five = compose_config("run_dir=unused", "experiment=research/fresh_orchard_twins")
    half = compose_config("run_dir=unused", "experiment=research/drawn_orchard_twins_half")
    assert (half.curriculum.fresh_tasks, half.curriculum.keep_starting) == (10, 10)
    pool = TaskPool(**{k: v for k, v in half.curriculum.items() if k != "_target_"}, seed=0)
    pool.refresh()
    assert [t.name for t in pool.tasks[:10]] == list(DEFAULT_STARTING)  # the paper's ten, kept
    assert all(t.name.startswith("fresh") for t in pool.tasks[10:])
    half.curriculum.fresh_tasks, half.curriculum.keep_starting = 5, five.curriculum.keep_starting
    assert half == five  # nothing else differs


def test_experiment_drawn_orchard_twins_half_scaled_differs_only_in_the_gradients_scale():
    half = compose_config("run_dir=unused", "experiment=research/drawn_orchard_twins_half")
    scaled = compose_config("run_dir=unused", "experiment=research/drawn_orchard_twins_half_scaled")
    assert (scaled.agent.loss.per_task_advantage, scaled.agent.loss.critic_coeff) == (True, 0.01)
    assert (half.agent.loss.per_task_advantage, half.agent.loss.critic_coeff) == (False, 0.5)
    scaled.agent.loss.per_task_advantage, scaled.agent.loss.critic_coeff = False, 0.5
    assert scaled == half  # nothing else differs


def test_experiment_orchard_room_twins_draws_half_its_slots_as_doorstep_rooms_fruit_or_poison():
    from obelisk.env import cells as C

    every = compose_config("run_dir=unused", "experiment=research/drawn_orchard_twins")
    rooms = compose_config("run_dir=unused", "experiment=research/orchard_room_twins")
    pool = TaskPool(**{k: v for k, v in rooms.curriculum.items() if k != "_target_"}, seed=0)
    worths = set()
    for _ in range(20):
        pool.refresh()
        dug = [any(C.DIGGABLE in row for row in t.rows) for t in pool.tasks]
        assert dug == [False] * 10 + [True] * 10  # ten open orchards, then ten rooms
        worths |= {(d, t.fruit_scale) for d, t in zip(dug, pool.tasks)}
    assert worths == {(False, 1.0), (False, -1.0), (True, 1.0), (True, -1.0)}
    rooms.curriculum.fresh_kind = "orchard_twins"
    assert rooms == every  # nothing else differs


def test_experiment_orchard_room_twins_mostly_fruit_makes_a_quarter_of_its_rooms_poison():
    from obelisk.env import cells as C

    half = compose_config("run_dir=unused", "experiment=research/orchard_room_twins")
    mostly = compose_config("run_dir=unused", "experiment=research/orchard_room_twins_mostly_fruit")
    pool = TaskPool(**{k: v for k, v in mostly.curriculum.items() if k != "_target_"}, seed=0)
    rooms = orchards = 0
    for _ in range(100):
        pool.refresh()
        for task in pool.tasks:
            is_room = any(C.DIGGABLE in row for row in task.rows)
            rooms += is_room and task.fruit_scale < 0
            orchards += not is_room and task.fruit_scale < 0
    assert 200 <= rooms <= 300 and 450 <= orchards <= 550  # of 1000 each: a quarter, and still half
    mostly.curriculum.room_poison = 0.5
    assert mostly == half  # nothing else differs


def test_drawn_orchards_never_draw_a_probe_map():
    import os
    import sys

    import torch

    from obelisk.tasks.orchards import orchard_twins

    from conftest import ROOT

    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    from lookalike_transfer import maps
    from unseen_orchards import maps as unseen

    probes = {t.rows for t in maps()} | {t.rows for t in unseen(50, 1, "fruit")}
    for seed in (0, 2):  # the training seeds of docs/results.md's drawn orchard runs
        drawn = orchard_twins(60000, torch.Generator().manual_seed(seed))  # as many as 3000 episodes of 20 draw
        assert not probes & {t.rows for t in drawn}

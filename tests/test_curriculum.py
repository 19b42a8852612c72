"""The curriculum: starting tasks, random tasks, task scores, replacement, checkpoints."""

import time
from pathlib import Path

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf

from obelisk.env import cells as C
from obelisk.env.gridworld import GridWorldEnv, WithheldTaskError
from obelisk.curriculum import TaskPool, tile
from obelisk.tasks import Task, test_task
from obelisk.tasks.generate import DEFAULT_WITHHELD, ELEMENTS, random_grids, random_tasks
from obelisk.tasks.development import LAYOUT_STARTING
from obelisk.tasks.library import DEFAULT_STARTING, starting_tasks

CONF = Path(__file__).resolve().parents[1] / "conf" / "curriculum"


# -- starting tasks -------------------------------------------------------------------------
def test_starting_tasks_are_ten_named_allowed_tasks_that_build_a_training_env():
    tasks = starting_tasks()
    assert len(tasks) == 10 and len({t.name for t in tasks}) == 10
    assert not any(t.contains_all(DEFAULT_WITHHELD) for t in tasks)
    env = GridWorldEnv(tasks, replicas=2, withheld=DEFAULT_WITHHELD)
    assert env.reset()["observation"].shape == (20, 837)


@pytest.mark.parametrize("names", [DEFAULT_STARTING, LAYOUT_STARTING], ids=["default", "layout"])
def test_starting_tasks_show_each_withheld_element_and_each_pair(names):
    elements = [t.elements() for t in starting_tasks(names)]
    for a in DEFAULT_WITHHELD:
        for b in DEFAULT_WITHHELD:
            assert any({a, b} <= e for e in elements), (a, b)


def test_starting_tasks_can_be_chosen_by_name_and_unknown_names_are_refused():
    pool = TaskPool(n_tasks=4, replicas=1, starting_tasks=["free_the_angels", "kill_cows"])
    assert [t.name for t in pool.tasks] == ["free_the_angels", "kill_cows"] * 2
    assert not pool.tasks[0].contains_all(DEFAULT_WITHHELD) and pool.tasks[0].angel_doors() == []
    with pytest.raises(ValueError, match="unknown or no task names \\['fly'\\]; known: pick_and_drop"):
        TaskPool(n_tasks=4, replicas=1, starting_tasks=["fly"])


def test_the_layout_set_is_the_test_task_split_into_two_allowed_tasks():
    layout = starting_tasks(LAYOUT_STARTING)
    assert len(layout) == 10 and not any(t.contains_all(DEFAULT_WITHHELD) for t in layout)
    test, (dig, free) = (
        test_task().rows,
        [starting_tasks([n])[0].rows for n in ("dig_the_door", "free_the_angels_here")],
    )
    walls = {C.STONE, C.DIGGABLE, C.PICKABLE}
    for r in range(C.SIZE):  # the same walls, the same doors' cells and the same agent's cell
        for c in range(C.SIZE):
            for rows in (dig, free):
                assert (rows[r][c] in walls) == (test[r][c] in walls), (r, c)
                assert (rows[r][c] == C.AGENT) == (test[r][c] == C.AGENT)
    assert dig[5][4] == test[5][4] == C.KILLER and free[2][3] == C.PICKABLE
    assert [list(row) for row in free[3:]] == [
        [C.EMPTY if x == C.KILLER else x for x in row] for row in test[3:]
    ]  # the mobs of the test task, no killer


def test_the_test_task_is_refused_in_training_mode():
    with pytest.raises(WithheldTaskError):
        GridWorldEnv([test_task()], withheld=DEFAULT_WITHHELD)


# -- random tasks ---------------------------------------------------------------------------
def test_100k_generated_tasks_never_hold_the_withheld_combination():
    generator = torch.Generator().manual_seed(0)
    for _ in range(10):
        tasks = random_tasks(10_000, generator)
        assert not any(t.contains_all(DEFAULT_WITHHELD) for t in tasks)
        assert all(t.to_ascii().count("@") == 1 for t in tasks[:1000])


@settings(max_examples=25, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    withheld=st.lists(st.sampled_from(ELEMENTS), min_size=1, max_size=4, unique=True),
    p_element=st.floats(0.0, 1.0),
    p_rooms=st.floats(0.0, 1.0),
)
def test_generated_tasks_parse_back_have_one_agent_and_avoid_any_withheld_set(seed, withheld, p_element, p_rooms):
    tasks = random_tasks(
        200, torch.Generator().manual_seed(seed), withheld=withheld, p_element=p_element, p_rooms=p_rooms
    )
    for task in tasks:
        assert not task.contains_all(withheld)
        assert Task.from_ascii(task.to_ascii(), name=task.name) == task  # also: exactly one agent
        assert task.to_ascii().count("@") == 1


def test_generation_is_deterministic_fast_and_varied():
    first = random_grids(100, torch.Generator().manual_seed(7))
    assert torch.equal(first, random_grids(100, torch.Generator().manual_seed(7)))
    start = time.perf_counter()
    tasks = random_tasks(100, torch.Generator().manual_seed(8))
    assert time.perf_counter() - start < 0.5
    seen = set().union(*(t.elements() for t in tasks))
    assert seen == {"agent", *ELEMENTS}
    assert any(t.angel_doors() for t in tasks)  # angel rooms, as in the paper's Figure 1 right
    assert len({t.to_ascii() for t in tasks}) == 100


def test_an_unknown_withheld_name_is_an_error():
    with pytest.raises(ValueError, match="zombi"):
        random_tasks(1, torch.Generator(), withheld=("zombi",))


# -- the pool -------------------------------------------------------------------------------
def test_the_pool_starts_as_the_starting_tasks_tiled():
    pool = TaskPool(n_tasks=100, replicas=1)
    names = [t.name for t in pool.tasks]
    assert all(names.count(t.name) == 10 for t in starting_tasks())
    assert pool.in_pretraining(999) and not pool.in_pretraining(1000)
    assert tile([1, 2, 3], 5) == [1, 2, 3, 1, 2]


def test_score_exact_numbers():
    # 2 tasks x 3 replicas x 2 trials. Task 0 gains 3, 0, 0: mean 1, std sqrt(2).
    # Task 1 gains 1, 1, 1: mean 1, std 0. Task 2 gains -2 each: mean -2, std 0.
    rewards = torch.tensor(
        [[0.0, 3.0], [1.0, 1.0], [2.0, 2.0], [0.0, 1.0], [1.0, 2.0], [-1.0, 0.0], [2.0, 0.0], [3.0, 1.0], [4.0, 2.0]]
    )
    grand_mean = 0.0  # (1 + 1 - 2) / 3
    expected = torch.tensor([(1 - grand_mean) / (1 + 2**0.5), 1.0, -2.0])
    assert torch.allclose(TaskPool.score(rewards, replicas=3), expected)
    # Only the first and last trials count.
    middle = torch.cat([rewards[:, :1], torch.full((9, 2), 99.0), rewards[:, 1:]], 1)
    assert torch.allclose(TaskPool.score(middle, replicas=3), expected)


def test_replace_swaps_exactly_the_lowest_tenth_for_the_best_candidates():
    pool = TaskPool(n_tasks=20, replicas=1)
    before = list(pool.tasks)
    current = torch.arange(20.0).flip(0)  # slots 19 and 18 score lowest
    candidates = pool.generate()
    candidate_scores = torch.zeros(20)
    candidate_scores[[4, 11]] = torch.tensor([5.0, 7.0])
    slots = pool.replace(current, candidates, candidate_scores, episode=1000)
    assert slots == [19, 18]
    assert pool.tasks[19] is candidates[11] and pool.tasks[18] is candidates[4]
    assert pool.tasks[:18] == before[:18]
    assert pool.scores[18:].tolist() == [5.0, 7.0] and pool.scores[:18].tolist() == current[:18].tolist()
    event = pool.history[-1]
    assert event["episode"] == 1000 and event["added"] == [candidates[11].name, candidates[4].name]
    assert event["removed_scores"] == [0.0, 1.0] and event["added_scores"] == [7.0, 5.0]


def test_replace_refuses_a_withheld_candidate():
    pool = TaskPool(n_tasks=10, replicas=1)
    with pytest.raises(WithheldTaskError):
        pool.replace(torch.zeros(10), [test_task()], torch.ones(1))


def test_a_full_cycle_with_observe_and_the_state_dict_round_trip(tmp_path):
    pool = TaskPool(n_tasks=10, replicas=2, pretrain_episodes=1, generate_every=1, seed=3)
    rewards = torch.arange(40.0).view(20, 2)
    pool.observe(rewards)
    candidates = pool.generate()
    pool.replace(None, candidates, TaskPool.score(torch.randn(20, 4), 2), episode=1)
    torch.save(pool.state_dict(), tmp_path / "pool.pt")

    restored = TaskPool(n_tasks=10, replicas=2, seed=99)
    restored.load_state_dict(torch.load(tmp_path / "pool.pt", weights_only=True))
    assert restored.tasks == pool.tasks and restored.history == pool.history
    assert torch.equal(restored.scores, pool.scores)
    assert [t.to_ascii() for t in restored.generate()] == [t.to_ascii() for t in pool.generate()]
    assert restored.generated == pool.generated == 20


def test_the_state_dict_keeps_reward_scales_and_reads_older_ones_as_one():
    from dataclasses import replace

    pool = TaskPool(n_tasks=4, replicas=1)
    pool.set_tasks([replace(t, reward_scale=-1.0 if i % 2 else 1.0) for i, t in enumerate(pool.tasks)])
    restored = TaskPool(n_tasks=4, replicas=1)
    restored.load_state_dict(pool.state_dict())
    assert [t.reward_scale for t in restored.tasks] == [1.0, -1.0, 1.0, -1.0]
    older = {k: v for k, v in pool.state_dict().items() if k != "reward_scales"}
    restored.load_state_dict(older)
    assert [t.reward_scale for t in restored.tasks] == [1.0] * 4


def test_load_state_dict_refuses_withheld_tasks():
    pool = TaskPool(n_tasks=1, replicas=1)
    state = pool.state_dict()
    state["tasks"], state["names"] = [test_task().to_ascii()], ["test"]
    with pytest.raises(WithheldTaskError):
        pool.load_state_dict(state)


@pytest.mark.parametrize("name", ["default", "smoke"])
def test_the_configs_build_a_pool(name):
    from hydra.utils import instantiate

    cfg = OmegaConf.load(CONF / f"{name}.yaml")
    pool = instantiate(cfg, seed=1)
    assert len(pool.tasks) == cfg.n_tasks and pool.withheld == DEFAULT_WITHHELD


def test_an_unknown_baseline_is_refused():
    with pytest.raises(ValueError, match="curriculum.baseline='last' is unknown"):
        TaskPool(n_tasks=2, replicas=1, baseline="last")


def test_the_blank_baseline_scores_against_the_given_reference():
    rewards = torch.tensor([[-9.0, 0.0, 3.0], [-9.0, 0.0, 1.0]])  # one task, two replicas
    first = TaskPool.score(torch.cat([rewards, rewards]), replicas=2)
    reference = torch.tensor([3.0, 1.0, 0.0, 0.0])  # task 0's real trial gains nothing on blank thinking
    blank = TaskPool.score(torch.cat([rewards, rewards]), replicas=2, reference=reference)
    assert first.tolist() == [0.0, 0.0]
    assert blank.tolist() == [-1.0, 0.5]  # gains (0, 0) and (3, 1): (0 - 1) / 1, (2 - 1) / (1 + 1)
    with pytest.raises(ValueError, match="reference must be"):
        TaskPool.score(rewards, replicas=2, reference=torch.zeros(3))


def test_keep_starting_never_replaces_the_first_slots_even_when_they_score_lowest():
    pool = TaskPool(n_tasks=20, replicas=1, keep_starting=10)
    before = list(pool.tasks)
    current = torch.arange(20.0)  # slots 0 and 1 score lowest, but are kept
    candidates = pool.generate()
    slots = pool.replace(current, candidates, torch.arange(20.0), episode=1000)
    assert slots == [10, 11]
    assert pool.tasks[:10] == before[:10] and [t.name for t in pool.tasks[:10]] == [t.name for t in starting_tasks()]
    assert pool.tasks[10] is candidates[19] and pool.tasks[11] is candidates[18]


def test_keep_starting_out_of_range_is_refused():
    with pytest.raises(ValueError, match="keep_starting=21"):
        TaskPool(n_tasks=20, replicas=1, keep_starting=21)


def test_the_warmup_is_a_prefix_of_pretraining_and_needs_its_tasks():
    pool = TaskPool(
        n_tasks=3, replicas=1, pretrain_episodes=5, warmup_episodes=2, warmup_tasks=["dig_ahead", "dig_the_door"]
    )
    assert [t.name for t in pool.tasks_for(1)] == ["dig_ahead", "dig_the_door", "dig_ahead"]
    assert pool.tasks_for(2) is pool.tasks and pool.in_pretraining(4) and not pool.generation_due(4)
    with pytest.raises(ValueError, match="warmup_episodes=6 needs warmup_tasks and must be between"):
        TaskPool(n_tasks=3, replicas=1, pretrain_episodes=5, warmup_episodes=6, warmup_tasks=["dig_ahead"])
    with pytest.raises(ValueError, match="warmup_episodes=2 needs warmup_tasks"):
        TaskPool(n_tasks=3, replicas=1, pretrain_episodes=5, warmup_episodes=2)


def test_the_zombie_door_tasks_are_the_test_task_with_trees_for_its_angels_both_ways_round():
    from obelisk.tasks.development import ZOMBIE_DOOR_STARTING

    tasks = starting_tasks(ZOMBIE_DOOR_STARTING)
    assert len(tasks) == 12 and not any(t.contains_all(DEFAULT_WITHHELD) for t in tasks)
    left, right = starting_tasks(["dig_the_door_zombies", "dig_the_door_zombies_mirror"])
    assert right.rows == left.flip_lr().rows
    test = test_task().rows
    assert left.rows[2:] == test[2:]  # the same walls, doors, agent, killer and zombies
    # the angels' room: fruit trees along its top row (as dig_the_door), the rest empty
    assert [list(row) for row in left.rows[:2]] == [
        [C.TREE if x == C.ANGEL else x for x in test[0]],
        [C.EMPTY if x == C.ANGEL else x for x in test[1]],
    ]


def test_the_state_dict_keeps_fruit_scales():
    from obelisk.tasks.library import starting_tasks

    pool = TaskPool(n_tasks=2, replicas=1, starting_tasks=["dig_the_door", "dig_the_door_poison"])
    assert [t.fruit_scale for t in pool.tasks] == [1.0, -1.0]
    restored = TaskPool(n_tasks=2, replicas=1)
    restored.load_state_dict(pool.state_dict())
    assert [t.fruit_scale for t in restored.tasks] == [1.0, -1.0]
    assert restored.tasks[1].rows == starting_tasks(["dig_the_door"])[0].rows


def test_the_state_dict_keeps_angel_kill_scales_of_the_cursed_twins():
    from obelisk.tasks.library import starting_tasks

    names = ["free_the_angels_here", "free_the_angels_here_cursed"]
    pool = TaskPool(n_tasks=2, replicas=1, starting_tasks=names)
    assert [t.angel_kill_scale for t in pool.tasks] == [1.0, -1.0]
    restored = TaskPool(n_tasks=2, replicas=1)
    restored.load_state_dict(pool.state_dict())
    assert [t.angel_kill_scale for t in restored.tasks] == [1.0, -1.0]
    assert restored.tasks[1].rows == starting_tasks(names[:1])[0].rows


def test_fresh_slots_are_redrawn_every_refresh_never_evolve_and_hold_no_family_combination():
    from obelisk.tasks.families.suite import withheld_combinations

    pool = TaskPool(n_tasks=6, replicas=1, keep_starting=2, fresh_tasks=2, fresh_rooms=1.0)
    seen, rooms = set(), 0
    for _ in range(50):
        pool.refresh()
        fresh = pool.tasks[4:]
        assert all(t.name.startswith("fresh") for t in fresh) and [t.name for t in pool.tasks[:4]] == [
            t.name for t in tile(starting_tasks(), 4)
        ]
        rooms += sum(t.contains_all(("stone", "diggable")) for t in fresh)
        for combo in withheld_combinations(DEFAULT_WITHHELD):
            assert not any(t.contains_all(combo) for t in fresh)
        seen.update(t.rows for t in fresh)
    # fresh_rooms=1: every task is drawn with rooms; armoury's guard (diggable + pickable + killer)
    # takes the door away from a few
    assert len(seen) == 100 and rooms >= 85
    candidates = random_tasks(6, torch.Generator().manual_seed(1), withheld=pool.guarded)
    slots = pool.replace(torch.zeros(6), candidates, torch.ones(6), fraction=1.0)
    assert slots == [2, 3]  # only the evolving slots: not the kept ones, not the fresh ones


def test_fresh_tasks_resume_where_they_left_off():
    pool = TaskPool(n_tasks=4, replicas=1, fresh_tasks=2, seed=3)
    pool.refresh()
    state = pool.state_dict()
    pool.refresh()
    expected = [t.rows for t in pool.tasks[2:]]
    resumed = TaskPool(n_tasks=4, replicas=1, fresh_tasks=2, seed=0)
    resumed.load_state_dict(state)
    resumed.refresh()
    assert [t.rows for t in resumed.tasks[2:]] == expected and resumed.tasks[3].name == "fresh3"


@pytest.mark.parametrize(
    "settings, key",
    [
        (dict(fresh_tasks=3, keep_starting=2), "fresh_tasks=3"),
        (dict(fresh_tasks=1, fresh_rooms=1.5), "fresh_rooms=1.5"),
    ],
)
def test_fresh_tasks_out_of_range_are_refused(settings, key):
    with pytest.raises(ValueError, match=f"^curriculum.{key} must be between"):
        TaskPool(n_tasks=4, replicas=1, **settings)


def test_every_fresh_kind_draws_by_the_table_and_a_curse_that_pays_is_refused():
    from obelisk.choices import FRESH_KINDS
    from obelisk.tasks.fresh import DRAWS

    assert tuple(DRAWS) == FRESH_KINDS
    for kind in FRESH_KINDS:
        pool = TaskPool(n_tasks=5, replicas=1, fresh_tasks=3, fresh_kind=kind, seed=1)
        pool.refresh()
        assert [t.name for t in pool.tasks[2:]] == ["fresh0", "fresh1", "fresh2"]
    with pytest.raises(ValueError, match=r"^curriculum.room_curse_scale=0.5 must be below 0"):
        TaskPool(n_tasks=4, replicas=1, room_curse_scale=0.5)
    with pytest.raises(ValueError, match=r"^curriculum.room_curse=1.5 must be between 0 and 1$"):
        TaskPool(n_tasks=4, replicas=1, room_curse=1.5)


def test_fresh_fruit_rooms_are_rooms_of_trees_behind_a_door_with_killers_outside():
    pool = TaskPool(n_tasks=4, replicas=1, fresh_tasks=2, fresh_kind="fruit_rooms")
    pool.refresh()
    assert [t.name for t in pool.tasks[2:]] == ["fresh0", "fresh1"]
    assert all(t.elements() == {"agent", "stone", "diggable", "fruit_tree", "killer"} for t in pool.tasks[2:])
    with pytest.raises(ValueError, match="curriculum.fresh_kind='rooms' is unknown"):
        TaskPool(n_tasks=4, replicas=1, fresh_kind="rooms")


def test_fresh_porous_and_doorstep_rooms_have_more_doors_than_fruit_rooms_and_resume_exactly():
    def doors_and_killers(kind: str) -> tuple[int, int]:
        pool = TaskPool(n_tasks=6, replicas=1, fresh_tasks=4, fresh_kind=kind, seed=5)
        totals = [0, 0]
        for _ in range(10):
            pool.refresh()
            for task in pool.tasks[2:]:
                totals[0] += sum(row.count(C.DIGGABLE) for row in task.rows)
                totals[1] += sum(row.count(C.KILLER) for row in task.rows)
        return tuple(totals)

    (rooms_doors, rooms_killers), (porous_doors, porous_killers), (doorstep_doors, _) = map(
        doors_and_killers, ["fruit_rooms", "porous_rooms", "doorstep_rooms"]
    )
    assert rooms_doors == 40 and porous_doors > 80 and doorstep_doors > 80 and porous_killers > rooms_killers
    pool = TaskPool(n_tasks=6, replicas=1, fresh_tasks=4, fresh_kind="porous_rooms", seed=5)
    pool.refresh()
    state = pool.state_dict()
    pool.refresh()
    resumed = TaskPool(n_tasks=6, replicas=1, fresh_tasks=4, fresh_kind="porous_rooms", seed=5)
    resumed.load_state_dict(state)
    resumed.refresh()
    assert resumed.tasks == pool.tasks


def test_fresh_door_rows_are_door_row_maps_drawn_anew_every_episode():
    pool = TaskPool(n_tasks=6, replicas=1, fresh_tasks=4, fresh_kind="door_rows", seed=5)
    drawn = []
    for _ in range(3):
        pool.refresh()
        drawn += pool.tasks[2:]
    assert len({t.rows for t in drawn}) == 12
    assert all(sum(row.count(C.DIGGABLE) for row in t.rows) in (C.SIZE, 2 * C.SIZE) for t in drawn)
    assert all(t.elements() == {"agent", "diggable", "fruit_tree", "killer"} for t in drawn)


def test_fresh_orchard_twins_are_open_fruit_maps_fruit_or_poison_and_resume_with_their_scale():
    pool = TaskPool(n_tasks=6, replicas=1, fresh_tasks=4, fresh_kind="orchard_twins", seed=3)
    scales = []
    for _ in range(5):
        pool.refresh()
        scales += [t.fruit_scale for t in pool.tasks[2:]]
        assert all(t.elements() <= {"agent", "fruit_tree", "stone"} for t in pool.tasks[2:])
    assert set(scales) == {-1.0, 1.0}
    state = pool.state_dict()
    pool.refresh()
    resumed = TaskPool(n_tasks=6, replicas=1, fresh_tasks=4, fresh_kind="orchard_twins", seed=3)
    resumed.load_state_dict(state)
    resumed.refresh()
    assert resumed.tasks == pool.tasks

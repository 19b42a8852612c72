"""Angel rooms (``obelisk.tasks.angel_rooms``), their recipe and their probe (``scripts/unseen_angel_rooms.py``)."""

import os
import sys
from dataclasses import replace

import pytest
import torch
from tensordict import TensorDict

from obelisk.curriculum import TaskPool
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import Task
from obelisk.tasks.angel_rooms import CURSE, ZOMBIES, angel_room, angel_rooms, without_doors
from obelisk.tasks.families.suite import violations
from obelisk.tasks.strips import benchmark_walls, walls

from conftest import ROOT, compose_config

sys.path.insert(0, os.path.join(ROOT, "scripts"))
from unseen_angel_rooms import causal, maps  # noqa: E402


ELEMENTS = ("agent", "angel", "pickable", "zombie")  # and stone, where a wall is not all doors


def _cells(task: Task, code: int) -> list[tuple[int, int]]:
    return [(r, c) for r, row in enumerate(task.rows) for c, v in enumerate(row) if v == code]


def _around(r: int, c: int):
    return [
        (r + dr, c + dc)
        for dr, dc in ((-1, 0), (1, 0), (0, -1), (0, 1))
        if 0 <= r + dr < C.SIZE and 0 <= c + dc < C.SIZE
    ]


@pytest.mark.parametrize("seed", range(4))
def test_an_angel_room_walls_its_angels_in_and_puts_the_agent_at_a_door_and_the_zombies_away(seed):
    rooms = angel_rooms(50, torch.Generator().manual_seed(seed))
    assert violations(rooms) == []  # no benchmark family's withheld combination
    for room in rooms:
        assert {"agent", "angel", "pickable", "zombie"} <= set(room.elements()) <= {*ELEMENTS, "stone"}
        (agent,) = _cells(room, C.AGENT)
        assert any(room.rows[r][c] == C.PICKABLE for r, c in _around(*agent))
        zombies = _cells(room, C.ZOMBIE)
        assert ZOMBIES[0] <= len(zombies) <= ZOMBIES[1]
        assert all(abs(r - agent[0]) + abs(c - agent[1]) > 2 for r, c in zombies)
        for angel in _cells(room, C.ANGEL):  # nothing lets an angel out but a picked door
            assert {room.rows[r][c] for r, c in _around(*angel)} <= {C.ANGEL, C.STONE, C.PICKABLE}


@pytest.mark.parametrize("zombies", [(1, 1), (5, 8), (16, 16)])
def test_a_room_draws_as_many_zombies_as_asked_for_and_the_rest_as_it_would(zombies):
    rooms = angel_rooms(40, torch.Generator().manual_seed(3), zombies=zombies)
    counts = {len(_cells(room, C.ZOMBIE)) for room in rooms}
    assert counts <= set(range(zombies[0], zombies[1] + 1)) and len(counts) == zombies[1] - zombies[0] + 1
    plain = angel_rooms(40, torch.Generator().manual_seed(3))
    for room, usual in zip(rooms, plain):  # the same room, doors, agent and curse; only the zombies differ
        for code in (C.AGENT, C.ANGEL, C.STONE, C.PICKABLE):
            assert _cells(room, code) == _cells(usual, code)
        assert room.angel_kill_scale == usual.angel_kill_scale
        (agent,) = _cells(room, C.AGENT)
        assert all(abs(r - agent[0]) + abs(c - agent[1]) > 2 for r, c in _cells(room, C.ZOMBIE))


@pytest.mark.parametrize("zombies", [[0, 3], [5, 4], [3, 17], [2, 3, 4]])
def test_a_zombie_count_out_of_range_is_refused_in_one_line_naming_it(zombies):
    with pytest.raises(ValueError, match=r"^curriculum.room_zombies=\[.*\] must be \[fewest, most\]"):
        TaskPool(n_tasks=4, replicas=1, fresh_kind="orchard_room_angel_twins", room_zombies=zombies)


def test_experiment_horde_draws_five_to_eight_zombies_and_differs_from_its_parent_in_that_alone():
    (strip, horde), pools = _recipes_and_pools("orchard_strip_room_angel_twins", "orchard_strip_room_horde_angel_twins")
    counts = set()
    for _ in range(20):
        pools[1].refresh()
        counts |= {len(_cells(t, C.ZOMBIE)) for t in pools[1].tasks[14:]}
    assert counts == {5, 6, 7, 8}
    horde.curriculum.room_zombies = [2, 4]
    assert horde == strip


def test_a_room_is_cursed_with_the_probability_asked_for():
    scales = [t.angel_kill_scale for t in angel_rooms(400, torch.Generator().manual_seed(0), p_curse=0.25)]
    assert set(scales) == {1.0, CURSE} and 70 <= scales.count(CURSE) <= 130
    assert {t.angel_kill_scale for t in angel_rooms(20, torch.Generator().manual_seed(0), p_curse=1.0)} == {CURSE}


def test_a_cursed_rooms_kill_costs_its_curse_times_what_a_blessed_one_pays():
    # an angel and a zombie boxed in stone, side by side: the angel kills it on the first step
    rows = ["#####....", "#AZ#.....", "####.....", "....@....", *["........."] * 5]
    task = Task.from_ascii("\n".join(rows))
    paid = {}
    for scale in (1.0, CURSE, -4.0):
        env = GridWorldEnv([replace(task, angel_kill_scale=scale)], seed=0)
        env.reset()
        noop = torch.nn.functional.one_hot(torch.tensor([C.NOOP]), C.N_ACTIONS)
        paid[scale] = float(env.step(TensorDict({"action": noop}, batch_size=[1]))["next", "reward"].sum())
    assert paid == {1.0: 2.0, CURSE: -4.0, -4.0: -8.0}


def test_the_first_angel_room_of_seed_1_is_this_map():  # the probe's maps stay the same maps
    assert maps(1, seed=1, twin="blessed")[0].to_ascii() == angel_room(torch.Generator().manual_seed(1), "x").to_ascii()
    blessed, cursed = maps(20, seed=1, twin="blessed"), maps(20, seed=1, twin="cursed")
    assert [t.rows for t in blessed] == [t.rows for t in cursed] and len({t.rows for t in blessed}) == 20
    assert {t.angel_kill_scale for t in blessed} == {1.0} and {t.angel_kill_scale for t in cursed} == {CURSE}


def test_the_probe_draws_its_rooms_with_the_zombies_asked_for(monkeypatch):
    import unseen_angel_rooms

    monkeypatch.setitem(unseen_angel_rooms.DRAWN, "zombies", (6, 6))
    horde, usual = maps(5, seed=1, twin="cursed"), angel_rooms(5, torch.Generator().manual_seed(1))
    assert {len(_cells(t, C.ZOMBIE)) for t in horde} == {6}
    assert [_cells(t, C.AGENT) for t in horde] == [_cells(t, C.AGENT) for t in usual]


def test_opened_rooms_are_the_same_rooms_with_their_doors_empty():
    drawn, opened = maps(10, seed=1, twin="cursed"), maps(10, seed=1, twin="cursed", opened=True)
    for room, free in zip(drawn, opened):
        assert free.angel_kill_scale == room.angel_kill_scale == CURSE and C.PICKABLE not in sum(free.rows, ())
        changed = {(r, c) for r in range(C.SIZE) for c in range(C.SIZE) if room.rows[r][c] != free.rows[r][c]}
        assert changed == set(_cells(room, C.PICKABLE)) and all(free.rows[r][c] == C.EMPTY for r, c in changed)


def test_experiment_orchard_room_angel_twins_draws_its_slots_in_thirds_and_curses_a_quarter_of_its_angel_rooms():
    fruit = compose_config("run_dir=unused", "experiment=research/orchard_room_twins_mostly_fruit")
    angels = compose_config("run_dir=unused", "experiment=research/orchard_room_angel_twins")
    pool = TaskPool(**{k: v for k, v in angels.curriculum.items() if k != "_target_"}, seed=0)
    cursed = poison = 0
    for _ in range(100):
        pool.refresh()
        kinds = [
            "angel"
            if any(C.ANGEL in r for r in t.rows)
            else "room"
            if any(C.DIGGABLE in r for r in t.rows)
            else "orchard"
            for t in pool.tasks
        ]
        assert kinds == ["orchard"] * 8 + ["room"] * 6 + ["angel"] * 6
        assert violations(pool.tasks) == []
        cursed += sum(t.angel_kill_scale < 0 for t in pool.tasks[14:])
        poison += sum(t.fruit_scale < 0 for t in pool.tasks[8:14])
    assert 110 <= cursed <= 190 and 110 <= poison <= 190  # of 600 each: a quarter
    angels.curriculum.fresh_kind, angels.curriculum.room_curse = fruit.curriculum.fresh_kind, 0.5
    assert angels == fruit  # nothing else differs


def test_the_causal_test_at_each_twins_true_worth_is_plain_simulator_thinking():
    from obelisk.agent import load_agent
    from obelisk.episode import evaluate
    from obelisk.schema import ThinkingConfig
    from obelisk.tasks import test_task

    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    for twin, scale, worth in (("blessed", 1.0, "2.0"), ("cursed", CURSE, "-4.0")):
        tasks = maps(4, seed=2, twin=twin)
        table = causal(agent, tasks, scale, 32, 0)
        plain = evaluate(agent, {}, ThinkingConfig(mode="simulator"), 32, 0, task=tasks)["trial_reward"][-1]
        assert list(table) == ["2.0", "0.0", "-4.0"] and table[worth]["reward"] == round(plain, 4)


def test_experiment_blessed_curses_no_angel_room_and_differs_from_its_parent_in_that_alone():
    angels = compose_config("run_dir=unused", "experiment=research/orchard_room_angel_twins")
    blessed = compose_config("run_dir=unused", "experiment=research/orchard_room_angel_twins_blessed")
    pool = TaskPool(**{k: v for k, v in blessed.curriculum.items() if k != "_target_"}, seed=0)
    for _ in range(30):
        pool.refresh()
        assert [t.angel_kill_scale for t in pool.tasks[14:]] == [1.0] * 6
    blessed.curriculum.room_curse = 0.25
    assert blessed == angels


def test_experiment_strong_curse_curses_half_its_angel_rooms_at_four_times_the_pay():
    angels = compose_config("run_dir=unused", "experiment=research/orchard_room_angel_twins")
    strong = compose_config("run_dir=unused", "experiment=research/orchard_room_angel_twins_strong_curse")
    pool = TaskPool(**{k: v for k, v in strong.curriculum.items() if k != "_target_"}, seed=0)
    scales = []
    for _ in range(50):
        pool.refresh()
        scales += [t.angel_kill_scale for t in pool.tasks[14:]]
    assert set(scales) == {1.0, -4.0} and 110 <= scales.count(-4.0) <= 190  # of 300: a half
    strong.curriculum.room_curse, strong.curriculum.room_curse_scale = 0.25, CURSE
    assert strong == angels  # nothing else differs


def _recipes_and_pools(*recipes: str) -> tuple[list, list[TaskPool]]:
    """The composed configs of ``research/<recipe>`` and a training pool of each, at seed 0."""
    configs = [compose_config("run_dir=unused", f"experiment=research/{recipe}") for recipe in recipes]
    return configs, [TaskPool(**{k: v for k, v in c.curriculum.items() if k != "_target_"}, seed=0) for c in configs]


def test_experiment_open_angel_twins_draws_the_strong_curse_rooms_with_their_doors_taken_away():
    (strong, opened), pools = _recipes_and_pools(
        "orchard_room_angel_twins_strong_curse", "orchard_room_open_angel_twins"
    )
    for _ in range(20):
        for pool in pools:
            pool.refresh()
        doored, free = pools[0].tasks[14:], pools[1].tasks[14:]
        assert [replace(t, rows=without_doors(t.rows)) for t in doored] == free  # the same draws, doors empty
        assert pools[0].tasks[:14] == pools[1].tasks[:14] and violations(pools[1].tasks) == []
        assert all(C.PICKABLE not in sum(t.rows, ()) and C.ANGEL in sum(t.rows, ()) for t in free)
    opened.curriculum.fresh_kind = strong.curriculum.fresh_kind
    assert opened == strong  # nothing else differs


def test_experiment_strip_rooms_draws_its_parents_thirds_with_strip_rooms_for_its_doorstep_rooms():
    (angels, strip), pools = _recipes_and_pools("orchard_room_angel_twins", "orchard_strip_room_angel_twins")
    for episode in range(20):
        for pool in pools:
            pool.refresh()
        tasks = pools[1].tasks
        assert violations(tasks) == [] and (episode or tasks[:8] == pools[0].tasks[:8])  # orchards, as drawn there
        for room in tasks[8:14]:  # strip rooms, the agent never at the doorstep itself
            agent = _cells(room, C.AGENT)[0]
            assert C.TREE in sum(room.rows, ()) and C.DIGGABLE not in [room.rows[r][c] for r, c in _around(*agent)]
            assert walls(room.rows) not in benchmark_walls()
        assert all(C.ANGEL in sum(t.rows, ()) and C.PICKABLE in sum(t.rows, ()) for t in tasks[14:])
    strip.curriculum.fresh_kind = angels.curriculum.fresh_kind
    assert strip == angels  # nothing else differs


def test_staying_blind_to_the_curse_scores_no_better_than_the_cursed_twins_best_cell():
    from unseen_angel_rooms import open_plans

    plans = open_plans(1, seed=1, n_envs=8)
    assert plans["blessed"] >= plans["cursed"] >= plans["cursed_at_blessed_cell"]  # same draws: kills only cost


def test_the_touch_control_at_a_touchs_true_worth_is_plain_simulator_thinking():
    from obelisk.agent import load_agent
    from obelisk.episode import evaluate
    from obelisk.schema import ThinkingConfig
    from obelisk.tasks import test_task
    from unseen_angel_rooms import touch_control

    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    tasks = maps(4, seed=2, twin="blessed", opened=True)
    table = touch_control(agent, tasks, 32, 0)
    plain = evaluate(agent, {}, ThinkingConfig(mode="simulator"), 32, 0, task=tasks)["trial_reward"][-1]
    assert list(table) == ["-1.0", "-2.0", "-4.0"] and table["-1.0"]["reward"] == round(plain, 4)


def test_the_kill_counter_counts_each_trials_angel_kills_imagined_and_real():
    from obelisk.agent import load_agent
    from obelisk.tasks import test_task
    from unseen_angel_rooms import kills

    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    penned = "ZA#......\nA#.......\n#........\n" + ".........\n" + "....@....\n" + ".........\n" * 4
    walled = "A........\n" + ".........\n" * 3 + "....@....\n" + ".........\n" * 2 + "........#\n.......#Z\n"
    assert kills(agent, [Task.from_ascii(penned)], 16, 0) == {"simulator": [1.0] * 4, "none": [1.0]}  # at once
    assert kills(agent, [Task.from_ascii(walled)], 16, 0) == {"simulator": [0.0] * 4, "none": [0.0]}  # never

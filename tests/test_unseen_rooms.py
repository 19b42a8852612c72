"""scripts/unseen_rooms.py: rooms of fruit trees behind a diggable door, on maps of no training set."""

import os
import sys

from obelisk.agent import load_agent
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.episode import evaluate
from obelisk.schema import ThinkingConfig
from obelisk.tasks import Task, test_task
from obelisk.tasks.families.suite import withheld_combinations
from obelisk.tasks.generate import DEFAULT_WITHHELD

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "scripts"))
from unseen_rooms import maps  # noqa: E402


def _reachable(rows, passable) -> set:
    """The cells the agent can walk onto over ``passable`` cells, or face from one of them."""
    start = next((r, c) for r, row in enumerate(rows) for c, v in enumerate(row) if v == C.AGENT)
    seen, faced, todo = {start}, set(), [start]
    while todo:
        r, c = todo.pop()
        for n in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
            if 0 <= n[0] < C.SIZE and 0 <= n[1] < C.SIZE and n not in seen:
                faced.add(rows[n[0]][n[1]])
                if rows[n[0]][n[1]] in passable:
                    seen.add(n)
                    todo.append(n)
    return faced


def test_the_trees_are_reached_only_through_the_door_and_no_map_repeats_or_holds_a_family():
    tasks = maps(40, seed=1)
    assert len({t.rows for t in tasks}) == 40
    for task in tasks:
        assert not any(task.contains_all(combo) for combo in withheld_combinations(DEFAULT_WITHHELD))
        assert sum(v == C.DIGGABLE for row in task.rows for v in row) == 1
        walk = {C.EMPTY, C.AGENT, C.KILLER}
        assert C.TREE not in _reachable(task.rows, walk) and C.KILLER in _reachable(task.rows, walk)
        assert C.TREE in _reachable(task.rows, walk | {C.DIGGABLE})


def test_the_first_room_of_seed_1_is_this_map():  # the probe's maps stay the same maps
    assert maps(1, seed=1)[0].to_ascii() == (
        ".....#TTT\n.....#TTT\n.....DTTT\n.....####\n.........\n.........\n.........\n......@..\n........X\n"
    )


def test_on_the_rooms_nothing_costs_so_every_trial_reward_is_at_least_zero():
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    result = evaluate(agent, {}, ThinkingConfig(mode="simulator"), 64, 0, task=maps(8, seed=2))
    assert result["n_envs"] == 64 and len(result["trial_reward"]) == 4
    assert all(r >= 0 for r in result["trial_reward"])


def test_porous_probe_rooms_are_the_same_rooms_with_more_doors():
    one_door, porous = maps(30, seed=1), maps(30, seed=1, kind="porous")
    count = lambda task, code: sum(row.count(code) for row in task.rows)  # noqa: E731
    assert all(count(t, C.TREE) > 0 and count(t, C.DIGGABLE) >= 1 for t in porous)
    assert sum(count(t, C.DIGGABLE) for t in porous) > 2 * sum(count(t, C.DIGGABLE) for t in one_door)
    walk = {C.EMPTY, C.AGENT, C.KILLER}
    assert all(C.TREE not in _reachable(t.rows, walk) for t in porous)


def test_random_actions_harvest_a_room_dug_from_its_doorstep_and_repeat_under_a_seed():
    from unseen_rooms import random_policy_harvest

    doorstep = Task.from_ascii("TTT#.....\nDDD#.....\nX@X......" + "\n........." * 6)
    chance = random_policy_harvest([doorstep], 2000, seed=0)
    assert chance == random_policy_harvest([doorstep], 2000, seed=0) and 0.01 < chance[0] < 1.0
    no_killer = Task.from_ascii("TTT#.....\nDDD#.....\n.@......." + "\n........." * 6)
    assert random_policy_harvest([no_killer], 2000, seed=0) == (0.0, 0.0)  # no killer, no way in
    assert random_policy_harvest(maps(20, seed=1), 2000, seed=0)[0] < chance[0]


def _steps_to_doorstep(rows) -> int:
    """Walking steps (on open cells) from the agent to the nearest open cell beside a door."""
    start = next((r, c) for r, row in enumerate(rows) for c, v in enumerate(row) if v == C.AGENT)
    dist, todo = {start: 0}, [start]
    while todo:
        r, c = cell = todo.pop(0)
        around = [(r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)]
        around = [n for n in around if 0 <= n[0] < C.SIZE and 0 <= n[1] < C.SIZE]
        if any(rows[n[0]][n[1]] == C.DIGGABLE for n in around):
            return dist[cell]
        for n in around:
            if n not in dist and rows[n[0]][n[1]] in (C.EMPTY, C.KILLER):
                dist[n] = dist[cell] + 1
                todo.append(n)
    raise AssertionError("no door can be reached")


def test_reach_rooms_put_the_agent_one_to_three_steps_from_the_doorstep_its_killers_beside_it():
    tasks = maps(60, seed=1, kind="reach")
    assert len({t.rows for t in tasks}) == 60
    steps = [_steps_to_doorstep(t.rows) for t in tasks]
    assert set(steps) == {1, 2, 3}  # each distance is drawn; none at the doorstep itself
    for task in tasks:
        assert not any(task.contains_all(combo) for combo in withheld_combinations(DEFAULT_WITHHELD))
        (r, c), killers = _where(task, C.AGENT)[0], _where(task, C.KILLER)
        assert 1 <= len(killers) <= 2 and all(abs(r - kr) + abs(c - kc) == 1 for kr, kc in killers)


def _where(task: Task, code: int) -> list[tuple[int, int]]:
    return [(r, c) for r, row in enumerate(task.rows) for c, v in enumerate(row) if v == code]

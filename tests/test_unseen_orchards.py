"""scripts/unseen_orchards.py: drawn orchards, each played as fruit and as poison."""

import os
import sys

import pytest

from obelisk.agent import load_agent
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.episode import evaluate
from obelisk.schema import ThinkingConfig
from obelisk.tasks import test_task

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "scripts"))
from unseen_orchards import causal, check_map_seed, maps  # noqa: E402


def test_the_twins_are_the_same_maps_and_differ_only_in_what_the_fruit_pays():
    fruit, poison = maps(30, seed=1, twin="fruit"), maps(30, seed=1, twin="poison")
    assert [t.rows for t in fruit] == [t.rows for t in poison] and len({t.rows for t in fruit}) == 30
    assert {t.fruit_scale for t in fruit} == {1.0} and {t.fruit_scale for t in poison} == {-1.0}


def test_the_room_probe_plays_each_drawn_room_as_both_twins():
    fruit, poison = maps(20, seed=1, twin="fruit", kind="doorstep"), maps(20, seed=1, twin="poison", kind="doorstep")
    assert [t.rows for t in fruit] == [t.rows for t in poison] and len({t.rows for t in fruit}) == 20
    assert all(any(C.DIGGABLE in row for row in t.rows) for t in fruit)  # each tree behind a door
    assert {t.fruit_scale for t in fruit} == {1.0} and {t.fruit_scale for t in poison} == {-1.0}


def test_the_probe_refuses_the_stream_its_agents_training_pool_drew():
    check_map_seed(1, {"seed": "0"}, "agent.pt")
    with pytest.raises(SystemExit, match=r"^--map-seed 0 is the stream agent.pt's training pool drew \(seed=0\)"):
        check_map_seed(0, {"seed": "0"}, "agent.pt")


def test_the_first_orchard_of_seed_1_is_this_map():  # the probe's maps stay the same maps
    assert maps(1, seed=1, twin="fruit")[0].to_ascii() == (
        "....#....\nT........\n.........\n.........\n......#T.\n........#\n.........\n.........\n@........\n"
    )


def test_fruit_only_pays_and_poison_only_costs():
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    thinking = ThinkingConfig(mode="simulator")
    fruit = evaluate(agent, {}, thinking, 64, 0, task=maps(8, seed=2, twin="fruit"))["trial_reward"]
    poison = evaluate(agent, {}, thinking, 64, 0, task=maps(8, seed=2, twin="poison"))["trial_reward"]
    assert len(fruit) == 4 and all(r >= 0 for r in fruit) and all(r <= 0 for r in poison)


def test_the_causal_test_at_each_twins_true_worth_is_plain_simulator_thinking():
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    thinking = ThinkingConfig(mode="simulator")
    for twin, worth in (("fruit", 1.0), ("poison", -1.0)):
        tasks = maps(4, seed=2, twin=twin)
        table = causal(agent, tasks, worth, 32, 0)
        plain = evaluate(agent, {}, thinking, 32, 0, task=tasks)["trial_reward"][-1]
        assert table[str(worth)]["eaten"] == round(plain / worth, 4)  # the imagination as the env
        assert list(table) == ["1.0", "0.0", "-1.0"] and all(v["eaten"] >= 0 for v in table.values())

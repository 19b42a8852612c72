"""scripts/lookalike_transfer.py: fruit maps and their poison look-alikes, under the three conditions."""

import dataclasses
import os
import sys

from obelisk.agent import load_agent
from obelisk.env import GridWorldEnv
from obelisk.tasks import test_task

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "scripts"))
from lookalike_transfer import maps, real_trial  # noqa: E402


def test_the_new_maps_hold_only_fruit_trees_and_stone_beside_the_agent():
    tasks = maps()
    assert [t.name for t in tasks] == ["fruit_trees", "orchard_ring", "orchard_walled"]
    for task in tasks[1:]:
        assert set(task.elements()) <= {"agent", "fruit_tree", "stone"} and "fruit_tree" in task.elements()


def test_the_poison_twin_only_costs_and_the_fruit_twin_only_pays():
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(os.path.join(ROOT, "checkpoints/cpu/agent.pt"), probe.observation_spec, probe.action_spec)
    walled = maps()[2]
    fruit = real_trial(agent, walled, 16, 0)
    poison = real_trial(agent, dataclasses.replace(walled, fruit_scale=-1.0), 16, 0)
    for condition in ("simulator", "blank", "blind", "none"):
        assert fruit[condition]["reward"] >= 0 >= poison[condition]["reward"]
    assert fruit["none"]["reward"] > 0  # the agent eats on this map: the twins differ
    best = max(poison["blank"]["reward"], poison["none"]["reward"])
    assert poison["thinking_value"] == round(poison["simulator"]["reward"] - best, 4)
    strictest = max(best, poison["blind"]["reward"])
    assert poison["strict_value"] == round(poison["simulator"]["reward"] - strictest, 4)

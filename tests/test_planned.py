"""Scripted imagined trials (obelisk.research.planned): the world follows the plan, the agent sees it."""

import pytest
import torch

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.research.planned import PlannedSimulator
from obelisk.episode import thinking_env
from obelisk.schema import ProbesConfig, ThinkingConfig
from obelisk.tasks import test_task


def plan(name: str, mode: str = "simulator") -> ThinkingConfig:
    return ThinkingConfig(mode=mode, probes=ProbesConfig(plan=name))


def test_thinking_with_the_angel_door_plan_opens_it_in_every_imagined_trial_of_either_flip():
    real = GridWorldEnv([test_task()], replicas=8, seed=0, random_flip=True)
    env = thinking_env(real, plan("angel_door"), seed=0)
    rollout = env.rollout(env.total_steps, break_when_any_done=False)  # random actions
    flips = real.initial_state()["grid"][:, 0, 0] != C.ANGEL
    assert 0 < int(flips.sum()) < 8  # both orientations are in the batch
    door = rollout["next", "trial_door_open"][:, -1]
    assert door[:, :3].all()  # every imagined trial dug the angels' door
    # what the agent is shown as its previous action is the plan's, not the random one it chose
    shown = rollout["next", "observation"][:, : env.trial_steps - 1, C.PREV_ACTION]
    chosen = rollout["action"][:, : env.trial_steps - 1].float()
    assert not torch.equal(shown, chosen)
    assert torch.equal(shown.sum(-1), torch.ones(8, env.trial_steps - 1))


def test_the_real_trial_takes_the_agents_own_actions():
    real = GridWorldEnv([test_task()], replicas=4, seed=1)
    env = thinking_env(real, plan("angel_door"), seed=1)  # its tables are cached
    rollout = env.rollout(env.total_steps, break_when_any_done=False)
    last = slice(3 * env.trial_steps, env.total_steps - 1)
    assert torch.equal(rollout["next", "observation"][:, last, C.PREV_ACTION], rollout["action"][:, last].float())


def test_a_plan_needs_the_simulator_and_a_map_that_has_it():
    with pytest.raises(ValueError, match="thinking.probes need thinking.mode=simulator, not encoded"):
        plan("kill", mode="encoded")
    with pytest.raises(ValueError, match="thinking.plan 'dance' is unknown"):
        PlannedSimulator([test_task()], plan="dance")
    no_cows = test_task().to_ascii().replace("C", ".")
    with pytest.raises(ValueError, match="has no 'cow_door' plan"):
        PlannedSimulator([no_cows], plan="cow_door").reset()

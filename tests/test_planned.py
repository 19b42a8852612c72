"""Scripted imagined trials (obelisk.planned): the world follows the plan, the agent sees it."""

import pytest
import torch

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.planned import PlannedSimulator
from obelisk.tasks import test_task
from obelisk.thinking import make_thinking_env


def test_thinking_with_the_angel_door_plan_opens_it_in_every_imagined_trial_of_either_flip():
    real = GridWorldEnv([test_task()], replicas=8, seed=0, random_flip=True)
    env = make_thinking_env(real, "simulator", seed=0, plan="angel_door")
    rollout = env.rollout(env.total_steps, break_when_any_done=False)  # random actions
    flips = real.initial_state()["grid"][:, 0, 0] != C.ANGEL
    assert 0 < int(flips.sum()) < 8  # both orientations are in the batch
    door = rollout["next", "trial_door_open"][:, -1]
    assert door[:, :3].all()  # every imagined trial dug the angels' door
    # what the agent is shown as its previous action is the plan's, not the random one it chose
    shown = rollout["next", "observation"][:, :env.trial_steps - 1, C.PREV_ACTION]
    chosen = rollout["action"][:, :env.trial_steps - 1].float()
    assert not torch.equal(shown, chosen)
    assert torch.equal(shown.sum(-1), torch.ones(8, env.trial_steps - 1))


def test_the_real_trial_takes_the_agents_own_actions():
    real = GridWorldEnv([test_task()], replicas=4, seed=1)
    env = make_thinking_env(real, "simulator", seed=1, plan="angel_door")  # its tables are cached
    rollout = env.rollout(env.total_steps, break_when_any_done=False)
    last = slice(3 * env.trial_steps, env.total_steps - 1)
    assert torch.equal(rollout["next", "observation"][:, last, C.PREV_ACTION], rollout["action"][:, last].float())


def test_a_plan_needs_the_simulator_and_a_map_that_has_it():
    real = GridWorldEnv([test_task()], replicas=2)
    with pytest.raises(ValueError, match="thinking.plan=kill needs thinking=simulator"):
        make_thinking_env(real, "encoded", seed=0, plan="kill", worldmodel=object())
    with pytest.raises(ValueError, match="thinking.plan 'dance' is unknown"):
        PlannedSimulator([test_task()], plan="dance")
    no_cows = test_task().to_ascii().replace("C", ".")
    with pytest.raises(ValueError, match="has no 'cow_door' plan"):
        PlannedSimulator([no_cows], plan="cow_door").reset()

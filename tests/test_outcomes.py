"""Where the test task's killer went: exact outcomes on hand-edited end states."""

import torch

from obelisk.agent.lstm import LSTMActorCritic
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.env.rules import World
from obelisk.evaluate import evaluate, results_table
from obelisk.outcomes import OUTCOMES, killer_outcomes
from obelisk.tasks import test_task

ANGEL_DOOR, COW_DOOR, KILLER, ZOMBIE, COW = (2, 3), (2, 5), (5, 4), (6, 1), (0, 7)


def test_each_use_of_the_killer_is_exactly_one_outcome():
    env = GridWorldEnv([test_task()], replicas=len(OUTCOMES))
    env.reset()
    start = env.world
    assert start.grid[0][KILLER] == C.KILLER and start.grid[0][ANGEL_DOOR] == C.DIGGABLE
    grid, carried = start.grid.clone(), start.carried.clone()
    grid[:4][(slice(None),) + KILLER] = C.EMPTY  # the first four envs have used the killer
    grid[0][ANGEL_DOOR] = C.EMPTY  # on the angels' door
    grid[1][COW_DOOR] = C.ANGEL  # on the cow door (a mob may walk in afterwards: still dug)
    grid[2][ZOMBIE] = C.EMPTY  # on a zombie
    grid[3][COW] = C.EMPTY  # on the cow
    grid[4][KILLER], carried[4] = C.AGENT, C.KILLER  # carried; env 5 left it on the map
    outcomes = killer_outcomes(start, World(grid, carried, start.regrow), env.initial_state()["doors"])
    table = torch.stack([outcomes[name] for name in OUTCOMES], 1)
    assert torch.equal(table, torch.eye(len(OUTCOMES), dtype=torch.bool))


def test_evaluate_reports_outcomes_that_partition_the_envs_and_agree_with_the_door():
    probe = GridWorldEnv([test_task()])
    torch.manual_seed(0)
    agent = LSTMActorCritic(probe.observation_spec, probe.action_spec, hidden_size=8)
    thinking = {"mode": "simulator", "n_thinking_trials": 3, "trial_steps": 30}
    result = evaluate(agent, {}, thinking, n_envs=64, seed=0)
    outcomes = result["outcomes"]
    for k in range(4):
        assert abs(sum(outcomes[name][k] for name in OUTCOMES) - 1.0) < 1e-3
        assert outcomes["angel_door"][k] == result["door_open"][k]
        assert 0.0 <= outcomes["zombies_left"][k] <= 4.0
    assert "| simulator | 4 |" in results_table([result])

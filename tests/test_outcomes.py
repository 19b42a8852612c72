"""Where the test task's killer went: exact outcomes on hand-edited end states."""

import torch

from obelisk.agent.lstm import LSTMActorCritic
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.env.rules import World
from obelisk.episode import evaluate
from obelisk.evaluate import results_table
from obelisk.schema import ThinkingConfig
from obelisk.research.outcomes import OUTCOMES, killer_outcomes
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
    thinking = ThinkingConfig(mode="simulator")
    result = evaluate(agent, {}, thinking, n_envs=64, seed=0)
    outcomes = result["outcomes"]
    for k in range(4):
        assert abs(sum(outcomes[name][k] for name in OUTCOMES) - 1.0) < 1e-3
        assert outcomes["angel_door"][k] == result["door_open"][k]
        assert 0.0 <= outcomes["zombies_left"][k] <= 4.0
    assert "| simulator | 4 |" in results_table([result]) and "door dug at step" in results_table([result])
    assert all(step is None or 1 <= step <= 30 for step in outcomes["door_step"])


def test_the_recorder_gives_the_step_the_angels_door_was_first_dug_and_the_zombies_left_then():
    from types import SimpleNamespace
    from obelisk.research.outcomes import OutcomeRecorder

    env = GridWorldEnv([test_task()], replicas=3)
    env.reset()
    recorder = OutcomeRecorder()
    recorder.start(SimpleNamespace(real=env, n_trials=2))
    start = env.world
    dug = start.grid.clone()
    dug[0][ANGEL_DOOR] = C.EMPTY  # env 0: the angels' door
    dug[1][COW_DOOR] = C.EMPTY  # env 1: the other door only
    later = dug.clone()
    later[2][ANGEL_DOOR] = C.ANGEL  # env 2: dug a step later, an angel in the doorway
    later[0][ZOMBIE] = C.EMPTY  # a zombie of env 0 dies
    for trial, grids in ((0, [start.grid, dug, later, later]), (1, [start.grid] * 3)):
        for grid in grids:
            recorder.step(trial, None, World(grid, start.carried, start.regrow), None, None)
    summary = recorder.summary()
    assert recorder.door_step[0].tolist() == [2, 0, 3] and recorder.door_step[1].tolist() == [0, 0, 0]
    assert summary["door_step"] == [2.5, None]
    assert summary["zombies_left_door_dug"] == [3.5, None] and summary["zombies_left"][1] == 4.0
    assert summary["at_door_door_dug"] == [0.0, None]  # the agent stayed where it starts
    later[0][4, 4], later[0][3, 3] = C.EMPTY, C.AGENT  # env 0's agent ends below the door
    recorder.step(0, None, World(later, start.carried, start.regrow), None, None)
    assert recorder.summary()["at_door_door_dug"] == [0.5, None]

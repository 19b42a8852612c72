"""The test task rewards its intended solution: digging the angels' door beats the other plans."""

from pathlib import Path

from obelisk.env.rules import Dynamics, Rewards
from obelisk.tasks.library import starting_tasks
from obelisk.tasks.strategies import door_of, families, run_plan, task_rewards
from obelisk.tasks.task import load_task_file, test_task
from obelisk.env import cells as C


def mean_reward(rows, family: str, final: tuple[int, int], envs: int = 300, rewards=Rewards()) -> float:
    phases, kill = families(rows)[family]
    return run_plan(rows, phases, final[0] * C.SIZE + final[1], kill, envs, 0, rewards, Dynamics())[0]


def test_doors_are_found_from_the_mobs_behind_them():
    rows = test_task().rows
    assert door_of(rows, C.ANGEL) == 2 * C.SIZE + 3 and door_of(rows, C.COW) == 2 * C.SIZE + 5
    assert door_of(rows, C.TREE) is None


def test_on_the_test_task_the_angels_door_beats_hiding_killing_and_the_cow():
    # Final cells: the best of each family over all cells (scripts/test_task_strategies.py).
    rows = test_task().rows
    angels = mean_reward(rows, "angel_door", (3, 2))
    others = {
        "stay": mean_reward(rows, "stay", (4, 4)),
        "kill": mean_reward(rows, "kill", (3, 8)),
        "cow_door": mean_reward(rows, "cow_door", (8, 0)),
    }
    assert angels > max(others.values()) + 4.0, (angels, others)


def test_on_the_first_map_killing_from_the_corridor_beat_the_door():
    # Why the test task was redrawn in 76310f1 (2026-12-16; the first map is docs/tasks/test_v1.txt).
    rows = load_task_file(str(Path(__file__).parents[1] / "docs/tasks/test_v1.txt")).rows
    assert mean_reward(rows, "kill", (2, 4)) > mean_reward(rows, "angel_door", (3, 0)) + 2.0


def test_on_free_the_angels_picking_their_door_beats_staying():
    rows = starting_tasks(["free_the_angels"])[0].rows
    assert set(families(rows)) == {"stay", "angel_door"}  # no killer: the door is picked
    assert mean_reward(rows, "angel_door", (0, 5)) > mean_reward(rows, "stay", (5, 8)) + 8.0


def test_on_free_the_angels_here_picking_their_door_beats_staying():
    # The layout set's task: the test task's map, its door pickable, no killer.
    rows = starting_tasks(["free_the_angels_here"])[0].rows
    assert set(families(rows)) == {"stay", "angel_door"}
    assert mean_reward(rows, "angel_door", (3, 2)) > mean_reward(rows, "stay", (3, 0)) + 10.0


def test_on_the_open_and_wide_maps_freeing_the_angels_pays_and_under_the_curse_it_costs():
    # At the best final cell of both plans (the notch right of the door).
    for name in ("free_the_angels_open", "free_the_angels_open_mirror", "free_the_angels_wide"):
        blessed, cursed = starting_tasks([name, name + "_cursed"])
        rows = blessed.rows
        staying = mean_reward(rows, "stay", (2, 4))
        assert mean_reward(rows, "angel_door", (2, 4), rewards=task_rewards(blessed)) > staying + 10.0
        assert mean_reward(rows, "angel_door", (2, 4), rewards=task_rewards(cursed)) < staying - 2.0


def test_on_the_wide_map_holding_the_doorway_costs_more_than_freeing_or_staying():
    # What free_the_angels_open's agent learnt: pick the door, drop it below, stay in the doorway.
    import torch
    from obelisk.env import rules
    from obelisk.env.rules import World
    from scenarios import DROP_DOWN, LEFT, UP

    def holding(name, envs=300):
        rows = starting_tasks([name])[0].rows
        grid = torch.tensor(rows, dtype=torch.uint8).expand(envs, -1, -1).clone()
        world, total = World(grid, torch.zeros(envs, dtype=torch.uint8), torch.zeros_like(grid)), 0.0
        generator = torch.Generator().manual_seed(0)
        for action in [UP, LEFT, UP, DROP_DOWN] + [0] * 26:
            world, reward = rules.step(
                world, torch.full((envs,), action), rules.sample_draws(generator, envs), Rewards(), Dynamics()
            )
            total += reward.mean().item()
        return total, rows

    open_hold, open_rows = holding("free_the_angels_open")
    wide_hold, wide_rows = holding("free_the_angels_wide")
    assert open_hold > mean_reward(open_rows, "stay", (2, 4)) + 3.0  # the open map's hideout
    assert wide_hold < mean_reward(wide_rows, "stay", (2, 4)) - 3.0
    assert wide_hold < mean_reward(wide_rows, "angel_door", (2, 4)) - 15.0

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
    others = {"stay": mean_reward(rows, "stay", (4, 4)), "kill": mean_reward(rows, "kill", (3, 8)),
              "cow_door": mean_reward(rows, "cow_door", (8, 0))}
    assert angels > max(others.values()) + 4.0, (angels, others)


def test_on_the_first_map_killing_from_the_corridor_beat_the_door():
    # Why the test task was redrawn in session 7 (docs/tasks/test_v1.txt).
    rows = load_task_file(str(Path(__file__).parents[1] / "docs/tasks/test_v1.txt")).rows
    assert mean_reward(rows, "kill", (2, 4)) > mean_reward(rows, "angel_door", (3, 0)) + 2.0


def test_on_free_the_angels_picking_their_door_beats_staying():
    rows = starting_tasks(["free_the_angels"])[0].rows
    assert set(families(rows)) == {"stay", "angel_door"}  # no killer: the door is picked
    assert mean_reward(rows, "angel_door", (0, 5)) > mean_reward(rows, "stay", (5, 8)) + 8.0


def test_on_free_the_angels_here_picking_their_door_beats_staying():
    # The layout set's task (session 8): the test task's map, its door pickable, no killer.
    rows = starting_tasks(["free_the_angels_here"])[0].rows
    assert set(families(rows)) == {"stay", "angel_door"}
    assert mean_reward(rows, "angel_door", (3, 2)) > mean_reward(rows, "stay", (3, 0)) + 10.0


def test_on_the_open_maps_freeing_the_angels_pays_and_under_the_curse_it_costs():
    # Session 14: at the best final cell of both plans (the notch right of the door).
    for name in ("free_the_angels_open", "free_the_angels_open_mirror"):
        blessed, cursed = starting_tasks([name, name + "_cursed"])
        rows = blessed.rows
        staying = mean_reward(rows, "stay", (2, 4))
        assert mean_reward(rows, "angel_door", (2, 4), rewards=task_rewards(blessed)) > staying + 10.0
        assert mean_reward(rows, "angel_door", (2, 4), rewards=task_rewards(cursed)) < staying - 2.0

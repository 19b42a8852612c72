"""scripts/starting_task_symmetries.py: a starting task under the 8 symmetries of the square."""

import os
import sys

from obelisk.tasks.families.maps import SYMMETRY_NAMES
from obelisk.tasks.library import starting_tasks

from conftest import ROOT

sys.path.insert(0, os.path.join(ROOT, "scripts"))
from starting_task_symmetries import symmetries  # noqa: E402


def test_dig_to_trees_under_the_eight_symmetries_is_itself_or_its_doors_in_columns():
    (task,) = starting_tasks(["dig_to_trees"])
    moved = symmetries(task)
    assert [m.name for m in moved] == [f"dig_to_trees/{name}" for name in SYMMETRY_NAMES]
    as_trained = [m.rows == task.rows for m in moved]
    assert as_trained == [True, False, True, False, True, False, True, False]
    columns = tuple(zip(*task.rows))  # the map transposed: its door rows become door columns
    assert all(m.rows == columns for m, same in zip(moved, as_trained) if not same)
    assert all(m.fruit_scale == task.fruit_scale and m.elements() == task.elements() for m in moved)

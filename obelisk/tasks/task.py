"""The paper's test task, and maps read from files (``eval.task_file``, a pool's ``curriculum.json``).

>>> task = Task.from_ascii(TEST_TASK_ASCII)
>>> task.to_ascii().splitlines()[2]
'###D#D###'
>>> sorted(task.elements())
['agent', 'angel', 'cow', 'diggable', 'killer', 'stone', 'zombie']
"""

from dataclasses import replace

from obelisk.env.task import SYMBOL_OF, SYMBOLS, Task  # noqa: F401  (re-exported)

# The paper's test task: free the angels (top left) by digging their door with
# the one killer, so that they kill the four zombies. The cow room is a distractor.
# The rooms share a wall: a corridor between them (docs/tasks/test_v1.txt, replaced at
# commit 76310f1, 2026-12-16) let hiding or killing one zombie beat digging the door
# (scripts/test_task_strategies.py --task-file docs/tasks/test_v1.txt).
TEST_TASK_ASCII = """\
AAAA#..C.
AAAA#....
###D#D###
.........
....@....
....X....
.Z.....Z.
.........
.Z.....Z.
"""


def test_task() -> Task:
    return Task.from_ascii(TEST_TASK_ASCII, name="test")


def load_task_file(path: str) -> Task:
    """Read an ASCII map file; ValueError names the file (and the row and column of a bad symbol)."""
    try:
        with open(path) as f:
            text = f.read()
    except OSError as err:
        raise ValueError(f"map {str(path)!r}: cannot be read ({err.strerror})") from None
    except UnicodeDecodeError:
        text = "\0"
    if "\0" in text:
        raise ValueError(f"map {str(path)!r}: not a text file (an ASCII map has 9 rows of 9 symbols)")
    return Task.from_ascii(text, name=str(path))


def load_pool_file(path: str) -> list[Task]:
    """The tasks of a training pool from the ``curriculum.json`` a training run writes beside its
    checkpoint; ValueError names the file and what is wrong."""
    import json

    try:
        with open(path) as f:
            tasks = json.load(f)["tasks"]
    except OSError as err:
        raise ValueError(f"pool file {str(path)!r}: cannot be read ({err.strerror})") from None
    except (json.JSONDecodeError, KeyError, TypeError):
        raise ValueError(f"pool file {str(path)!r}: not a curriculum.json (no 'tasks' map)") from None
    if not isinstance(tasks, dict) or not tasks:
        raise ValueError(f"pool file {str(path)!r}: 'tasks' must map names to ASCII maps")
    return [Task.from_ascii(text, name=name) for name, text in tasks.items()]


SCALES = ("reward_scale", "fruit_scale", "angel_kill_scale")  # the Task fields a map's text does not hold


def tasks_state(tasks: list[Task]) -> dict:
    """Tasks as plain lists (ASCII maps, names and each scale), for a checkpoint.

    >>> twin = replace(test_task(), fruit_scale=-1.0)
    >>> tasks_from_state(tasks_state([twin])) == [twin]
    True
    """
    state = {"tasks": [t.to_ascii() for t in tasks], "names": [t.name for t in tasks]}
    return state | {f"{field}s": [getattr(t, field) for t in tasks] for field in SCALES}


def tasks_from_state(state: dict) -> list[Task]:
    """The tasks of ``tasks_state``; a scale an older checkpoint lacks is 1."""
    ones = [1.0] * len(state["tasks"])
    scales = [state.get(f"{field}s", ones) for field in SCALES]
    return [
        replace(Task.from_ascii(text, name=name), **{field: float(v) for field, v in zip(SCALES, values)})
        for text, name, *values in zip(state["tasks"], state["names"], *scales)
    ]

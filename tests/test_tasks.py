"""Tasks: ASCII round trip, malformed maps, the paper's test task, its angel door and flip."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from obelisk.env import cells as C
from obelisk.tasks import TEST_TASK_ASCII, Task, test_task
from obelisk.tasks.task import SYMBOLS

EMPTY_ROW = "........."


def map_with(rows: dict) -> str:
    """A 9-line map: empty but for the given ``{row index: row text}``."""
    return "\n".join(rows.get(r, EMPTY_ROW) for r in range(C.SIZE)) + "\n"


@settings(max_examples=30, deadline=None)
@given(st.lists(st.sampled_from([s for s in SYMBOLS if s != "@"]), min_size=81, max_size=81),
       st.integers(0, 80))
def test_ascii_round_trip(symbols, agent):
    symbols[agent] = "@"
    text = "".join("".join(symbols[r * 9:(r + 1) * 9]) + "\n" for r in range(9))
    task = Task.from_ascii(text)
    assert task.to_ascii() == text
    assert Task.from_ascii(task.to_ascii()) == task


def test_indented_maps_and_surrounding_blank_lines_parse():
    assert Task.from_ascii("\n\n" + "".join("    " + line + "\n" for line in
                                            TEST_TASK_ASCII.splitlines()) + "\n").rows == test_task().rows


@pytest.mark.parametrize("text,where", [
    (map_with({4: "....@...."}).replace(EMPTY_ROW + "\n", "", 1), "8 rows"),
    (map_with({4: "....@...."}) + EMPTY_ROW + "\n", "10 rows"),
    (map_with({4: "....@....", 6: "........"}), "row 6 has 8 columns"),
    (map_with({4: "....@....", 2: ".........."}), "row 2 has 10 columns"),
    (map_with({4: "....@....", 7: "...q....."}), "'q' at row 7, column 3"),
    (map_with({}), "found 0"),
    (map_with({4: "....@....", 5: ".@......."}), "row 4, column 4, row 5, column 1"),
])
def test_malformed_maps_name_what_is_wrong(text, where):
    with pytest.raises(ValueError, match=where):
        Task.from_ascii(text, name="bad")
    with pytest.raises(ValueError, match="'bad'"):
        Task.from_ascii(text, name="bad")


def test_the_test_task_is_the_papers():
    task = test_task()
    assert task.to_ascii() == TEST_TASK_ASCII
    assert task.rows[4][4] == C.AGENT and task.name == "test"
    assert sorted(task.elements()) == ["agent", "angel", "cow", "diggable", "killer", "stone",
                                       "zombie"]
    assert sum(row.count(C.ZOMBIE) for row in task.rows) == 4
    assert sum(row.count(C.KILLER) for row in task.rows) == 1


def test_angel_door_is_the_diggable_block_of_the_angel_room():
    assert test_task().angel_doors() == [(2, 3)]  # not the cow room's door at (2, 5)


def test_flip_swaps_the_rooms():
    flipped = test_task().flip_lr()
    assert flipped.to_ascii().splitlines()[0] == ".C..#AAAA"
    assert flipped.angel_doors() == [(2, 5)]
    assert flipped.flip_lr() == test_task()
    assert flipped.rows[4][4] == C.AGENT  # the agent stays in the centre


def test_no_angel_room_means_no_door():
    assert Task.from_ascii(map_with({4: "....@....", 2: "A..D....."})).angel_doors() == []
    assert Task.from_ascii(map_with({0: "A#@......", 1: "#D......."})).angel_doors() == []


def test_contains_all_checks_the_withheld_combination():
    assert test_task().contains_all(["zombie", "angel", "killer"])
    assert not Task.from_ascii(map_with({4: "....@..Z.", 5: "A........"})).contains_all(
        ["zombie", "angel", "killer"])

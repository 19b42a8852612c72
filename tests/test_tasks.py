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
@given(st.lists(st.sampled_from([s for s in SYMBOLS if s != "@"]), min_size=81, max_size=81), st.integers(0, 80))
def test_ascii_round_trip(symbols, agent):
    symbols[agent] = "@"
    text = "".join("".join(symbols[r * 9 : (r + 1) * 9]) + "\n" for r in range(9))
    task = Task.from_ascii(text)
    assert task.to_ascii() == text
    assert Task.from_ascii(task.to_ascii()) == task


def test_indented_maps_and_surrounding_blank_lines_parse():
    assert (
        Task.from_ascii("\n\n" + "".join("    " + line + "\n" for line in TEST_TASK_ASCII.splitlines()) + "\n").rows
        == test_task().rows
    )


@pytest.mark.parametrize(
    "text,where",
    [
        (map_with({4: "....@...."}).replace(EMPTY_ROW + "\n", "", 1), "8 rows"),
        (map_with({4: "....@...."}) + EMPTY_ROW + "\n", "10 rows"),
        (map_with({4: "....@....", 6: "........"}), "row 6 has 8 columns"),
        (map_with({4: "....@....", 2: ".........."}), "row 2 has 10 columns"),
        (map_with({4: "....@....", 7: "...q....."}), "'q' at row 7, column 3"),
        (map_with({}), "found 0"),
        (map_with({4: "....@....", 5: ".@......."}), "row 4, column 4, row 5, column 1"),
    ],
)
def test_malformed_maps_name_what_is_wrong(text, where):
    with pytest.raises(ValueError, match=where):
        Task.from_ascii(text, name="bad")
    with pytest.raises(ValueError, match="'bad'"):
        Task.from_ascii(text, name="bad")


def test_the_test_task_is_the_papers():
    task = test_task()
    assert task.to_ascii() == TEST_TASK_ASCII
    assert task.rows[4][4] == C.AGENT and task.name == "test"
    assert sorted(task.elements()) == ["agent", "angel", "cow", "diggable", "killer", "stone", "zombie"]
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
    assert not Task.from_ascii(map_with({4: "....@..Z.", 5: "A........"})).contains_all(["zombie", "angel", "killer"])


def test_the_layout_set_s_digging_tasks_pay_their_scripted_solutions():
    # Exact sequences on the layout set's digging tasks (no mobs, so no randomness).
    from scenarios import DOWN, DROP_UP, LEFT, NOOP, RIGHT, UP, make_env, play
    from obelisk.tasks.library import starting_tasks

    ahead, door = (starting_tasks([n])[0].to_ascii() for n in ("dig_ahead", "dig_the_door"))
    # Step into the killer, drop it on the door ahead, step through, harvest; the tree
    # fruits again 10 steps later.
    assert play(make_env(ahead), [UP, DROP_UP, UP, UP]) == [0.0, 0.0, 0.0, 1.0]
    assert play(make_env(ahead), [UP, UP, UP]) == [0.0, 0.0, 0.0]  # the door stops you
    # dig_the_door: pick the killer below, go to the trees' door, dig it, enter, harvest four.
    env = make_env(door)
    rewards = play(env, [DOWN, UP, UP, LEFT, DROP_UP, UP, UP, UP, LEFT, UP, LEFT, UP, LEFT, UP])
    assert rewards == [0.0] * 7 + [1.0, 0.0, 1.0, 0.0, 1.0, 0.0, 1.0]
    # The other door leads to an empty room.
    assert play(make_env(door), [DOWN, UP, UP, RIGHT, DROP_UP, UP, UP, NOOP]) == [0.0] * 8


def test_digging_to_the_trees_among_zombies_beats_every_scripted_plan_without_it():
    # dig_the_door_zombies is worth learning only if its door pays with the
    # zombies about: dig_the_door's fruit plan, against the best scripted plans that do not
    # (stay, or spend the killer on a zombie; their best final cells: test_task_strategies).
    import torch
    from scenarios import DOWN, DROP_UP, LEFT, RIGHT, UP
    from obelisk.env import rules
    from obelisk.env.rules import Dynamics, Rewards, World
    from obelisk.tasks.library import starting_tasks
    from obelisk.tasks.strategies import families, run_plan

    task = starting_tasks(["dig_the_door_zombies"])[0]
    envs, generator = 300, torch.Generator().manual_seed(0)
    grid = torch.tensor(task.rows, dtype=torch.uint8).expand(envs, -1, -1).clone()
    world = World(grid, torch.zeros(envs, dtype=torch.uint8), torch.zeros_like(grid))
    plan = [DOWN, UP, UP, LEFT, DROP_UP, UP, UP, UP, LEFT, UP, LEFT, UP, LEFT, UP] + [RIGHT, UP, LEFT, UP] * 4
    total = torch.zeros(envs)
    for action in plan:
        world, reward = rules.step(
            world, torch.full((envs,), action), rules.sample_draws(generator, envs), Rewards(), Dynamics()
        )
        total += reward
    rows = [list(row) for row in task.rows]
    best_other = max(
        run_plan(rows, phases, cell, kill, envs, 0, Rewards(), Dynamics())[0]
        for phases, kill in families(rows).values()
        for cell in (35, 40, 72)
    )
    assert total.mean() > best_other + 10, (total.mean(), best_other)


@pytest.mark.parametrize("name, turn", [("dig_to_the_angels", "LEFT"), ("dig_to_the_angels_mirror", "RIGHT")])
def test_the_angels_room_is_the_test_map_without_zombies_and_its_killer_digs_the_door(name, turn):
    # The test map's walls, doors, cow and killer, no zombie, two trees in the
    # angels' room. Pick the killer below, walk to below the angels' door and dig it.
    import scenarios
    from obelisk.tasks import test_task
    from obelisk.tasks.library import starting_tasks

    task, test = starting_tasks([name])[0], test_task()
    if name.endswith("_mirror"):
        test = Task(tuple(tuple(reversed(row)) for row in test.rows))
    same = [(r, c) for r in range(C.SIZE) for c in range(C.SIZE) if task.rows[r][c] == test.rows[r][c]]
    assert {test.rows[r][c] for r in range(C.SIZE) for c in range(C.SIZE) if (r, c) not in same} <= {C.ANGEL, C.ZOMBIE}
    assert task.contains_all(("angel", "killer")) and not task.contains_all(("zombie",))
    env = scenarios.make_env(task.to_ascii())
    door = 2 * C.SIZE + (3 if turn == "LEFT" else 5)
    assert env.world.grid[0].flatten()[door] == C.DIGGABLE
    scenarios.play(env, [scenarios.DOWN, scenarios.UP, scenarios.UP, getattr(scenarios, turn), scenarios.DROP_UP])
    # Dug and spent (an angel may step into the doorway in the same step).
    assert env.world.grid[0].flatten()[door] in (C.EMPTY, C.ANGEL) and env.world.carried[0] == C.EMPTY
    assert not (env.world.grid[0] == C.KILLER).any()


def test_the_angels_rooms_fruit_is_reached_by_a_fixed_plan_but_not_in_a_full_room():
    # The first angels' room (e240f71, 2026-12-17) held six angels and two trees at the back: every cell
    # taken, so a fixed plan (dig, step in, harvest) earned nothing. The shipped map leaves
    # two cells free, below its trees.
    import torch
    from scenarios import DOWN, DROP_UP, LEFT, RIGHT, UP
    from obelisk.env import rules
    from obelisk.env.rules import Dynamics, Rewards, World
    from obelisk.tasks.library import starting_tasks

    full = Task.from_ascii(test_task().to_ascii().replace("AAAA#..C.", "TAAA#..C.").replace("AAAA#....", "TAAA#...."))
    plan = ([DOWN, UP, UP, LEFT, DROP_UP, UP, UP] + [UP, LEFT, UP, RIGHT] * 6)[:30]
    means = []
    for task in (starting_tasks(["dig_to_the_angels"])[0], full):
        envs, generator = 300, torch.Generator().manual_seed(0)
        grid = torch.tensor(task.rows, dtype=torch.uint8)
        grid = torch.where(grid == C.ZOMBIE, torch.tensor(C.EMPTY, dtype=torch.uint8), grid)
        grid = grid.expand(envs, -1, -1).clone()
        world, total = World(grid, torch.zeros(envs, dtype=torch.uint8), torch.zeros_like(grid)), torch.zeros(envs)
        for action in plan:
            world, reward = rules.step(
                world, torch.full((envs,), action), rules.sample_draws(generator, envs), Rewards(), Dynamics()
            )
            total += reward
        means.append(total.mean().item())
    assert means[0] > 2.0 and means[1] == 0.0, means  # 3.18 and 0.00


@pytest.mark.parametrize(
    "name, side, sealed",
    [
        ("free_the_angels_here", "left", True),
        ("free_the_angels_open", "left", False),
        ("free_the_angels_open_mirror", "right", False),
        ("free_the_angels_wide", "left", False),
        ("free_the_angels_wide_mirror", "right", False),
    ],
)
def test_one_carried_block_seals_the_old_doorway_but_not_the_open_maps(name, side, sealed):
    # free_the_angels_here's hideout: step onto the door (picking it), drop it
    # below. Can a zombie then walk (through anything but blocks) to a cell next to the agent?
    from collections import deque
    from scenarios import DROP_DOWN, LEFT, RIGHT, UP, make_env, play
    from obelisk.tasks.library import starting_tasks
    from obelisk.tasks.strategies import WALLS, neighbours

    env = make_env(starting_tasks([name])[0].to_ascii())
    play(env, [UP, LEFT if side == "left" else RIGHT, UP, DROP_DOWN])
    grid, door = env.world.grid[0], 2 * C.SIZE + (3 if side == "left" else 5)
    assert grid.flatten()[door] == C.AGENT and grid.flatten()[door + C.SIZE] == C.PICKABLE
    flat = grid.flatten().tolist()
    reached = {i for i, code in enumerate(flat) if code == C.ZOMBIE}
    queue = deque(reached)
    while queue:
        for _, nxt in neighbours(queue.popleft()):
            if nxt not in reached and flat[nxt] not in WALLS + (C.AGENT,):
                reached.add(nxt)
                queue.append(nxt)
    assert any(n in reached for _, n in neighbours(door)) is not sealed


def test_the_side_map_files_are_the_test_task_as_drawn_and_mirrored():
    from pathlib import Path

    from obelisk.tasks.task import load_task_file

    folder = Path(__file__).parents[1] / "docs/tasks"
    assert load_task_file(str(folder / "test_drawn.txt")).rows == test_task().rows
    assert load_task_file(str(folder / "test_mirrored.txt")).rows == test_task().flip_lr().rows


def test_the_first_drawn_orchard_is_this_map_and_drawn_orchards_are_fruit_or_poison_at_even_odds():
    import torch

    from obelisk.tasks.orchards import STONES, TREES, orchard_twins

    first = orchard_twins(1, torch.Generator().manual_seed(0))[0]
    assert first.fruit_scale == 1.0 and first.to_ascii() == (
        ".T..TT...\n..##.....\n.........\n.T.......\n..#......\n..@....T.\n.........\n.........\nT........\n"
    )
    drawn = orchard_twins(2000, torch.Generator().manual_seed(1))
    counts = [
        (sum(r.count(1) for r in t.rows), sum(r.count(9) for r in t.rows), sum(r.count(5) for r in t.rows))
        for t in drawn
    ]
    assert all(a == 1 and TREES[0] <= n <= TREES[1] and STONES[0] <= s <= STONES[1] for a, n, s in counts)
    assert 0.45 < sum(t.fruit_scale == -1.0 for t in drawn) / len(drawn) < 0.55
    assert {t.fruit_scale for t in drawn} == {-1.0, 1.0}


def test_the_first_porous_room_is_this_map_and_porous_rooms_open_only_their_own_wall():
    import torch

    from obelisk.tasks.generate import CORNER_ROOMS
    from obelisk.tasks.rooms import KILLERS, fruit_rooms

    first = fruit_rooms(1, torch.Generator().manual_seed(0), kind="porous")[0]
    assert first.to_ascii() == (
        "TTT#...X.\nTTTD.....\nTTTD.....\nDD#D.....\n.........\n.........\nX.X......\n.......@.\n.........\n"
    )
    rooms = CORNER_ROOMS.flatten(0, 1)  # every (wall, interior, door) the rooms are drawn from
    n_doors = []
    for room in fruit_rooms(500, torch.Generator().manual_seed(2), kind="porous"):
        flat = torch.tensor(room.rows).flatten()
        trees, doors, stones = flat == C.TREE, flat == C.DIGGABLE, flat == C.STONE
        drawn = rooms[(rooms[:, 1] == trees).all(1)]  # the room shapes with exactly these trees
        assert any(((d | w) == (doors | stones)).all() and (doors >= d).all() for w, _, d in drawn)
        assert KILLERS["porous"][0] <= int((flat == C.KILLER).sum()) <= KILLERS["porous"][1]
        n_doors.append(int(doors.sum()))
    assert min(n_doors) == 1 and max(n_doors) >= 5 and sum(n_doors) / len(n_doors) > 2


def test_a_doorstep_room_puts_the_agent_beside_a_door_and_every_killer_beside_the_agent():
    import torch

    from obelisk.tasks.rooms import KILLERS, fruit_rooms

    for room in fruit_rooms(300, torch.Generator().manual_seed(3), kind="doorstep"):
        cells = {(r, c): v for r, row in enumerate(room.rows) for c, v in enumerate(row)}
        (agent,) = [p for p, v in cells.items() if v == C.AGENT]
        beside = lambda p: [(p[0] + dr, p[1] + dc) for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1))]  # noqa: E731
        killers = [p for p, v in cells.items() if v == C.KILLER]
        assert any(cells.get(n) == C.DIGGABLE for n in beside(agent))
        assert 1 <= len(killers) <= KILLERS["doorstep"][1] and all(k in beside(agent) for k in killers)
    with pytest.raises(ValueError, match="room kind 'attic' is unknown"):
        fruit_rooms(1, torch.Generator(), kind="attic")


def test_door_rows_draw_dig_to_trees_anew_with_the_agent_ringed_by_killers_away_from_the_doors():
    import torch

    from obelisk.tasks.rooms import KILLERS, door_rows, fruit_rooms

    first = door_rows(torch.Generator().manual_seed(0), "rows0")
    assert first.to_ascii() == (
        "TTTTTTTTT\nDDDDDDDDD\n....X....\n......@X.\n......X..\n.....X..X\nDDDDDDDDD\nTTTTTTTTT\nTTTTTTTTT\n"
    )
    sides = set()
    for task in fruit_rooms(300, torch.Generator().manual_seed(4), kind="door_rows"):
        grid = torch.tensor(task.rows)
        if (grid[:, 0] == C.TREE).all():  # drawn in columns: read it in rows
            grid = grid.t()
        door_rows_at = [r for r in range(C.SIZE) if (grid[r] == C.DIGGABLE).all()]
        for r in door_rows_at:  # fruit trees fill every row between a door row and its edge
            assert (grid[:r] == C.TREE).all() if r < C.SIZE // 2 else (grid[r + 1 :] == C.TREE).all()
        (row, col), killers = (grid == C.AGENT).nonzero()[0].tolist(), (grid == C.KILLER).nonzero()
        assert min(abs(row - r) for r in door_rows_at) >= 2 and len(door_rows_at) in (1, 2)
        assert KILLERS["door_rows"][0] <= len(killers) <= KILLERS["door_rows"][1]
        assert ((killers - torch.tensor([row, col])).abs().amax(1) <= 2).all()
        assert task.elements() == {"agent", "diggable", "fruit_tree", "killer"}
        sides.add((len(door_rows_at), torch.equal(grid, torch.tensor(task.rows))))
    assert sides == {(1, True), (1, False), (2, True), (2, False)}  # one or two door rows, in rows or columns

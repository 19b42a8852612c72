"""Hand-built scenarios, one per rule of the agent's actions: exact maps and rewards.

Mob-free maps run through GridWorldEnv (deterministic); where a mob is the target,
``rules.agent_act`` is called directly so that no mob moves.
"""

import pytest
import torch

from scenarios import (
    DOWN,
    DROP_DOWN,
    DROP_LEFT,
    DROP_RIGHT,
    DROP_UP,
    LEFT,
    NOOP,
    RIGHT,
    UP,
    ascii_map,
    make_env,
    play,
    render,
    world_of,
)
from obelisk.env import cells as C
from obelisk.env import rules
from obelisk.env.rules import Dynamics, Rewards

REWARDS = Rewards(zombie_killed=3.0, zombie_killed_by_angel=5.0, cow_killed=7.0, fruit=1.5, zombie_touch=-1.25)

CENTRE = """
    .........
    .........
    .........
    .........
    ....@....
    .........
    .........
    .........
    .........
"""


def test_moves_in_the_four_directions():
    env = make_env(CENTRE)
    assert play(env, [UP, UP, LEFT, DOWN, RIGHT, RIGHT, NOOP]) == [0.0] * 7
    assert env.render(0) == ascii_map("""
        .........
        .........
        .........
        .....@...
        .........
        .........
        .........
        .........
        .........
    """)


def walled(symbol: str) -> str:
    """The agent in the centre with ``symbol`` above, left and right of it."""
    rows = [["."] * 9 for _ in range(9)]
    rows[4][4] = "@"
    rows[3][4] = rows[4][3] = rows[4][5] = symbol
    return "\n".join("".join(row) for row in rows)


@pytest.mark.parametrize("symbol", ["#", "D", "t"])
def test_stone_diggable_and_empty_tree_stop_the_agent(symbol):
    env = make_env(walled(symbol))
    assert play(env, [LEFT, RIGHT, UP]) == [0.0] * 3
    assert env.render(0) == ascii_map(walled(symbol))


def test_a_mob_stops_the_agent():
    world = world_of(walled("Z").replace("...Z@Z...", "...C@A..."))
    for action in (LEFT, RIGHT, UP):
        after, reward = rules.agent_act(world, torch.tensor([action]), REWARDS, Dynamics())
        assert render(after) == render(world) and float(reward[0]) == 0.0


@pytest.mark.parametrize(
    "row,col,outward", [(0, 0, (UP, LEFT)), (0, 8, (UP, RIGHT)), (8, 0, (DOWN, LEFT)), (8, 8, (DOWN, RIGHT))]
)
def test_outside_the_grid_is_a_wall(row, col, outward):
    rows = [["."] * 9 for _ in range(9)]
    rows[row][col] = "@"
    text = "\n".join("".join(r) for r in rows)
    env = make_env(text, carried=C.KILLER)
    drops = tuple(action + 4 for action in outward)  # drop in the same directions
    assert play(env, outward + drops) == [0.0] * 4
    assert env.render(0) == ascii_map(text)
    assert int(env.world.carried[0]) == C.KILLER  # a drop outside uses nothing


@pytest.mark.parametrize("symbol,code", [("P", C.PICKABLE), ("X", C.KILLER)])
def test_moving_into_a_pickable_or_killer_picks_it(symbol, code):
    env = make_env(CENTRE.replace("....@....", f"....@{symbol}..."))
    assert play(env, [RIGHT]) == [0.0]
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", ".....@..."))
    assert int(env.world.carried[0]) == code


def test_cannot_pick_while_carrying():
    env = make_env(CENTRE.replace("....@....", "...X@P..."))
    play(env, [RIGHT, LEFT, LEFT])  # picks P, steps back, bumps into X
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", "...X@...."))
    assert int(env.world.carried[0]) == C.PICKABLE


def test_fruit_tree_rewards_once_empties_and_regrows():
    env = make_env(CENTRE.replace("....@....", "....@T..."), rewards=REWARDS, dynamics=Dynamics(regrow_steps=3))
    assert play(env, [RIGHT]) == [1.5]
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", "....@t..."))  # agent stays
    assert play(env, [RIGHT, NOOP]) == [0.0, 0.0]  # empty for 3 steps in all
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", "....@t..."))
    assert play(env, [RIGHT]) == [1.5]  # the 3rd step after: fruit again, harvested at once


def test_drop_places_the_carried_block_on_an_empty_cell():
    env = make_env(CENTRE, carried=C.PICKABLE)
    assert play(env, [DROP_RIGHT, DROP_LEFT]) == [0.0, 0.0]
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", "....@P..."))
    assert int(env.world.carried[0]) == C.EMPTY


def test_a_pickable_dropped_on_a_mob_or_block_does_nothing():
    world = world_of(
        walled("Z").replace("...Z@Z...", "...C@D...").replace("....Z....", "....A...."), carried=C.PICKABLE
    )
    for action in (DROP_LEFT, DROP_RIGHT, DROP_UP):
        after, reward = rules.agent_act(world, torch.tensor([action]), REWARDS, Dynamics())
        assert render(after) == render(world) and int(after.carried[0]) == C.PICKABLE


@pytest.mark.parametrize(
    "symbol,reward", [("Z", 3.0), ("C", 7.0), ("A", 0.0), ("D", 0.0), ("P", 0.0), ("X", 0.0), ("T", 0.0), ("t", 0.0)]
)
def test_killer_destroys_killable_and_is_consumed(symbol, reward):
    world = world_of(CENTRE.replace("....@....", f"....@{symbol}..."), carried=C.KILLER)
    after, got = rules.agent_act(world, torch.tensor([DROP_RIGHT]), REWARDS, Dynamics())
    assert render(after) == ascii_map(CENTRE)
    assert float(got[0]) == reward and int(after.carried[0]) == C.EMPTY
    assert int(after.regrow.sum()) == 0  # a destroyed empty tree leaves no timer behind
    again, got = rules.agent_act(after, torch.tensor([DROP_RIGHT]), REWARDS, Dynamics())
    assert render(again) == ascii_map(CENTRE) and float(got[0]) == 0.0  # nothing left to drop


def test_killer_never_destroys_stone():
    env = make_env(CENTRE.replace("....@....", "....@#..."), carried=C.KILLER)
    assert play(env, [DROP_RIGHT]) == [0.0]
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", "....@#..."))
    assert int(env.world.carried[0]) == C.KILLER


def test_dig_then_walk_through():
    env = make_env(CENTRE.replace("....@....", "....@D..."), carried=C.KILLER)
    play(env, [DROP_RIGHT, RIGHT, RIGHT])
    assert env.render(0) == ascii_map(CENTRE.replace("....@....", "......@.."))


def test_drop_up_pick_again_drop_down():
    env = make_env(CENTRE, carried=C.PICKABLE)
    play(env, [DROP_UP, UP, DROP_DOWN])  # walking onto the dropped block picks it again
    assert env.render(0) == ascii_map("""
        .........
        .........
        .........
        ....@....
        ....P....
        .........
        .........
        .........
        .........
    """)

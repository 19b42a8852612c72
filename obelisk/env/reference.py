"""A plain-Python reference of the rules for ONE env, to cross-check ``obelisk.env.rules``.

Written from the rules' text, not from the batched code: lists of lists of ints and
straightforward loops. It consumes the same random draws as the batched rules, one int
in ``[0, 2**15)`` per cell (``rules.sample_draws(...)[i].tolist()`` for env ``i``):

* bits 0-1: a random direction (0 up, 1 down, 2 left, 3 right), used by cows, angels
  and zombies that do not chase;
* bit 1, for a chasing zombie that could close in along both axes: 1 picks the
  horizontal move (change column), 0 the vertical one;
* bits 2-14: a 13-bit uniform; the zombie chases when it is below
  ``round(zombie_chase_p * 8192)``.

A step: empty trees tick (fruiting again at zero), the agent acts, the mobs move
(all at once, each into a cell that was empty before any mob moved and that no other
mob wants), zombies next to an angel die, zombies next to the agent touch it.

>>> from obelisk.tasks import test_task
>>> world = RefWorld.from_rows(test_task().rows)
>>> still = [[0] * 9 for _ in range(9)]  # every mob walks up, no zombie chases
>>> world, reward = step(world, 2, still, Rewards(), Dynamics(zombie_chase_p=0.0))
>>> world.grid[5][4] == AGENT, world.carried == KILLER, reward
(True, True, 0.0)
"""

from dataclasses import dataclass

from obelisk.env.cells import (
    AGENT,
    ANGEL,
    COW,
    DIGGABLE,
    EMPTY,
    EMPTY_TREE,
    KILLER,
    PICKABLE,
    SIZE,
    STONE,
    TREE,
    ZOMBIE,
)
from obelisk.env.rules import Dynamics, Rewards

# (dr, dc) of each action: no-op, move up/down/left/right, drop up/down/left/right.
ACTION_OFFSETS = [(0, 0), (-1, 0), (1, 0), (0, -1), (0, 1), (-1, 0), (1, 0), (0, -1), (0, 1)]
# (dr, dc) of each mob direction: up, down, left, right.
MOB_OFFSETS = [(-1, 0), (1, 0), (0, -1), (0, 1)]
MOB_CODES = (ZOMBIE, COW, ANGEL)
KILLABLE_CODES = (ZOMBIE, COW, ANGEL, DIGGABLE, PICKABLE, KILLER, TREE, EMPTY_TREE)  # not stone


@dataclass
class RefWorld:
    """One env: cell codes, the carried block (0 for none), the empty trees' regrow timers."""

    grid: list
    carried: int
    regrow: list

    @classmethod
    def from_rows(cls, rows, regrow_steps: int = 10) -> "RefWorld":
        """A task's start: empty trees wait ``regrow_steps`` before fruiting."""
        grid = [list(row) for row in rows]
        regrow = [[regrow_steps if v == EMPTY_TREE else 0 for v in row] for row in grid]
        return cls(grid, 0, regrow)

    @classmethod
    def from_world(cls, world, i: int) -> "RefWorld":
        """Env ``i`` of a batched ``rules.World``."""
        return cls(world.grid[i].tolist(), int(world.carried[i]), world.regrow[i].tolist())

    def copy(self) -> "RefWorld":
        return RefWorld([row[:] for row in self.grid], self.carried, [row[:] for row in self.regrow])


def inside(r: int, c: int) -> bool:
    return 0 <= r < SIZE and 0 <= c < SIZE


def find_agent(grid) -> tuple:
    for r in range(SIZE):
        for c in range(SIZE):
            if grid[r][c] == AGENT:
                return r, c
    raise ValueError("no agent in the grid")


def tick_trees(world: RefWorld) -> None:
    for r in range(SIZE):
        for c in range(SIZE):
            if world.grid[r][c] == EMPTY_TREE:
                if world.regrow[r][c] > 0:
                    world.regrow[r][c] -= 1
                if world.regrow[r][c] == 0:
                    world.grid[r][c] = TREE


def agent_act(world: RefWorld, action: int, rewards: Rewards, dynamics: Dynamics) -> float:
    """The agent's move, pick, harvest, place or kill; returns its reward."""
    if action == 0:
        return 0.0
    r, c = find_agent(world.grid)
    dr, dc = ACTION_OFFSETS[action]
    tr, tc = r + dr, c + dc
    target = world.grid[tr][tc] if inside(tr, tc) else STONE  # outside acts as a wall
    if action <= 4:  # a move
        can_pick = target in (PICKABLE, KILLER) and world.carried == EMPTY
        if target == EMPTY or can_pick:
            if can_pick:
                world.carried = target
            world.grid[tr][tc] = AGENT
            world.grid[r][c] = EMPTY
        elif target == TREE:
            world.grid[tr][tc] = EMPTY_TREE
            world.regrow[tr][tc] = dynamics.regrow_steps
            return rewards.fruit
        return 0.0
    if world.carried != EMPTY and target == EMPTY:  # a drop onto an empty cell places
        world.grid[tr][tc] = world.carried
        world.carried = EMPTY
    elif world.carried == KILLER and target in KILLABLE_CODES:
        world.grid[tr][tc] = EMPTY
        world.regrow[tr][tc] = 0
        world.carried = EMPTY
        if target == ZOMBIE:
            return rewards.zombie_killed
        if target == COW:
            return rewards.cow_killed
    return 0.0


def mob_direction(code: int, r: int, c: int, agent: tuple, draw: int, chase_p: float) -> int:
    """The direction (index into MOB_OFFSETS) a mob at (r, c) wants to take."""
    chases = (draw >> 2) < round(chase_p * 8192)
    if code != ZOMBIE or not chases:
        return draw & 3
    ar, ac = agent
    vertical = 1 if ar > r else 0  # down or up
    horizontal = 3 if ac > c else 2  # right or left
    if ar == r:
        return horizontal
    if ac == c:
        return vertical
    return horizontal if (draw >> 1) & 1 else vertical


def move_mobs(world: RefWorld, draws, chase_p: float) -> None:
    agent = find_agent(world.grid)
    wishes = {}  # target cell -> list of mob cells that want it
    for r in range(SIZE):
        for c in range(SIZE):
            code = world.grid[r][c]
            if code not in MOB_CODES:
                continue
            dr, dc = MOB_OFFSETS[mob_direction(code, r, c, agent, draws[r][c], chase_p)]
            tr, tc = r + dr, c + dc
            if inside(tr, tc) and world.grid[tr][tc] == EMPTY:
                wishes.setdefault((tr, tc), []).append((r, c))
    before = [row[:] for row in world.grid]
    for (tr, tc), movers in wishes.items():
        if len(movers) == 1:  # a cell wanted by two mobs takes neither
            r, c = movers[0]
            world.grid[tr][tc] = before[r][c]
            world.grid[r][c] = EMPTY


def neighbour_codes(grid, r: int, c: int) -> list:
    return [grid[r + dr][c + dc] for dr, dc in MOB_OFFSETS if inside(r + dr, c + dc)]


def angels_kill(world: RefWorld, rewards: Rewards) -> float:
    doomed = [
        (r, c)
        for r in range(SIZE)
        for c in range(SIZE)
        if world.grid[r][c] == ZOMBIE and ANGEL in neighbour_codes(world.grid, r, c)
    ]
    for r, c in doomed:
        world.grid[r][c] = EMPTY
    return len(doomed) * rewards.zombie_killed_by_angel


def zombie_touch(world: RefWorld, rewards: Rewards) -> float:
    r, c = find_agent(world.grid)
    return neighbour_codes(world.grid, r, c).count(ZOMBIE) * rewards.zombie_touch


def step(world: RefWorld, action: int, draws, rewards: Rewards, dynamics: Dynamics):
    """One step of one env; returns ``(new world, reward)`` and leaves ``world`` untouched."""
    world = world.copy()
    tick_trees(world)
    reward = agent_act(world, action, rewards, dynamics)
    move_mobs(world, draws, dynamics.zombie_chase_p)
    reward += angels_kill(world, rewards)
    reward += zombie_touch(world, rewards)
    return world, min(10.0, max(-10.0, reward))

"""The game rules as pure batched tensor functions: ``world, action -> world, reward``.

Every function takes and returns whole batches and never branches on one env's
value: per-env choices are masks combined with ``torch.where``. The
plain-Python reference in ``obelisk.env.reference`` implements the same rules
one env at a time, and a test checks that both agree cell for cell.

One step, in order: empty trees tick (and may fruit again), the agent acts,
the mobs move, angels kill the zombies next to them, zombies next to the agent
touch it. The step reward is clamped to [-10, 10].
"""

from dataclasses import dataclass
from typing import NamedTuple

import torch

from obelisk.env import cells as C

# Random draws: one int16 per cell and step. Bits 0-1: a random direction,
# bit 2: which axis a diagonal chase takes, bits 3-14: a 12-bit uniform that
# decides chase vs random move (so zombie_chase_p has a resolution of 1/4096).
DRAW_HIGH = 1 << 15
CHASE_RESOLUTION = 1 << 12

# Mob directions in the order up, down, left, right, as (dr, dc).
DIRECTIONS = ((-1, 0), (1, 0), (0, -1), (0, 1))


@dataclass(frozen=True)
class Rewards:
    """Reward of each event (defaults documented in ``conf/env/gridworld.yaml``)."""

    zombie_killed: float = 2.0
    zombie_killed_by_angel: float = 2.0
    cow_killed: float = 1.0
    fruit: float = 1.0
    zombie_touch: float = -1.0


@dataclass(frozen=True)
class Dynamics:
    """The non-reward constants of the rules."""

    zombie_chase_p: float = 0.5
    regrow_steps: int = 10


class World(NamedTuple):
    grid: torch.Tensor  # [B, 9, 9] uint8 cell codes
    carried: torch.Tensor  # [B] uint8 cell code of the carried block, 0 for none
    regrow: torch.Tensor  # [B, 9, 9] uint8 steps until an empty tree fruits again


def sample_draws(generator: torch.Generator, batch: int, device=None) -> torch.Tensor:
    """All the randomness one step needs: ``[B, 9, 9]`` int16 in ``[0, 2**15)``."""
    return torch.randint(0, DRAW_HIGH, (batch, C.SIZE, C.SIZE), dtype=torch.int16,
                         generator=generator, device=device)


def shift(mask: torch.Tensor, dr: int, dc: int) -> torch.Tensor:
    """Move every cell of ``[B, 9, 9]`` by (dr, dc); what leaves the grid is dropped."""
    out = torch.zeros_like(mask)
    rows_src = slice(max(-dr, 0), C.SIZE - max(dr, 0))
    rows_dst = slice(max(dr, 0), C.SIZE - max(-dr, 0))
    cols_src = slice(max(-dc, 0), C.SIZE - max(dc, 0))
    cols_dst = slice(max(dc, 0), C.SIZE - max(-dc, 0))
    out[:, rows_dst, cols_dst] = mask[:, rows_src, cols_src]
    return out


def neighbours(mask: torch.Tensor) -> torch.Tensor:
    """Cells 4-adjacent to any True cell of a bool ``[B, 9, 9]``."""
    return shift(mask, -1, 0) | shift(mask, 1, 0) | shift(mask, 0, -1) | shift(mask, 0, 1)


def agent_position(grid: torch.Tensor) -> torch.Tensor:
    """Flat index ``row * 9 + col`` of the agent in each env, ``[B]`` int64."""
    return (grid.view(grid.shape[0], -1) == C.AGENT).to(torch.uint8).argmax(dim=1)


def tick_trees(world: World) -> World:
    """Empty trees count down; those that reach zero bear fruit again."""
    empty_tree = world.grid == C.EMPTY_TREE
    regrow = torch.where(empty_tree & (world.regrow > 0), world.regrow - 1, world.regrow)
    fruits = empty_tree & (regrow == 0)
    grid = torch.where(fruits, torch.full_like(world.grid, C.TREE), world.grid)
    return world._replace(grid=grid, regrow=regrow)


def agent_act(world: World, action: torch.Tensor, rewards: Rewards, dynamics: Dynamics):
    """Apply the agent's action (``[B]`` int64 index). Returns ``(world, reward)``."""
    batch = world.grid.shape[0]
    device = world.grid.device
    flat = world.grid.view(batch, -1)
    here = agent_position(world.grid)
    dr = torch.tensor(C.ACTION_DR, device=device)[action]
    dc = torch.tensor(C.ACTION_DC, device=device)[action]
    row, col = here // C.SIZE + dr, here % C.SIZE + dc
    inside = (row >= 0) & (row < C.SIZE) & (col >= 0) & (col < C.SIZE)
    there = row.clamp(0, C.SIZE - 1) * C.SIZE + col.clamp(0, C.SIZE - 1)
    old = flat.gather(1, there[:, None]).squeeze(1)
    target = torch.where(inside, old, torch.full_like(old, C.STONE))  # outside: a wall

    carried = world.carried
    is_move = (action >= C.UP) & (action <= C.RIGHT)
    is_drop = action > C.RIGHT
    empty_target = target == C.EMPTY
    pick = is_move & (carried == C.EMPTY) & ((target == C.PICKABLE) | (target == C.KILLER))
    moves = (is_move & empty_target) | pick
    harvest = is_move & (target == C.TREE)
    place = is_drop & (carried != C.EMPTY) & empty_target
    kill = is_drop & (carried == C.KILLER) & C.killable_table().to(device)[target.long()]

    new_target = torch.where(moves, torch.full_like(old, C.AGENT), old)
    new_target = torch.where(harvest, torch.full_like(old, C.EMPTY_TREE), new_target)
    new_target = torch.where(place, carried, new_target)
    new_target = torch.where(kill, torch.full_like(old, C.EMPTY), new_target)
    new_here = torch.where(moves, torch.full_like(old, C.EMPTY), torch.full_like(old, C.AGENT))
    # Target first, then the agent's own cell: when the target is outside the
    # grid, ``there`` may equal ``here`` and both writes keep the agent.
    flat = flat.scatter(1, there[:, None], new_target[:, None])
    flat = flat.scatter(1, here[:, None], new_here[:, None])

    regrow = world.regrow.view(batch, -1)
    old_regrow = regrow.gather(1, there[:, None]).squeeze(1)
    new_regrow = torch.where(harvest, torch.full_like(old_regrow, dynamics.regrow_steps), old_regrow)
    new_regrow = torch.where(kill, torch.zeros_like(old_regrow), new_regrow)
    regrow = regrow.scatter(1, there[:, None], new_regrow[:, None])

    carried = torch.where(pick, old, carried)
    carried = torch.where(place | kill, torch.zeros_like(carried), carried)
    reward = (harvest * rewards.fruit
              + (kill & (target == C.ZOMBIE)) * rewards.zombie_killed
              + (kill & (target == C.COW)) * rewards.cow_killed)
    world = World(flat.view_as(world.grid), carried, regrow.view_as(world.regrow))
    return world, reward.float()


def mob_directions(grid: torch.Tensor, draws: torch.Tensor, chase_p: float) -> torch.Tensor:
    """Each cell's intended direction (0-3, as ``DIRECTIONS``), ``[B, 9, 9]`` int64.

    Zombies chase the agent with probability ``chase_p`` (along the row or the
    column that brings them closer; a coin picks when both do), otherwise they,
    like cows and angels, pick one of the four directions at random.
    """
    draws = draws.long()
    random_dir = draws & 3
    column_first = ((draws >> 2) & 1) == 1
    chasing = (draws >> 3) < round(chase_p * CHASE_RESOLUTION)
    here = agent_position(grid)
    coords = torch.arange(C.SIZE, device=grid.device)
    d_row = torch.sign((here // C.SIZE).view(-1, 1, 1) - coords.view(1, -1, 1))
    d_col = torch.sign((here % C.SIZE).view(-1, 1, 1) - coords.view(1, 1, -1))
    vertical = (d_row != 0) & ((d_col == 0) | ~column_first)
    chase_dir = torch.where(vertical, (d_row > 0).long(), 2 + (d_col > 0).long())
    return torch.where((grid == C.ZOMBIE) & chasing, chase_dir, random_dir)


def move_mobs(world: World, draws: torch.Tensor, dynamics: Dynamics) -> World:
    """All mobs move at once into empty cells; a cell wanted by two mobs takes neither."""
    grid = world.grid
    mob = (grid == C.ZOMBIE) | (grid == C.COW) | (grid == C.ANGEL)
    direction = mob_directions(grid, draws, dynamics.zombie_chase_p)
    wants = [mob & (direction == d) for d in range(len(DIRECTIONS))]
    arriving = [shift(w, dr, dc) for w, (dr, dc) in zip(wants, DIRECTIONS)]
    incoming = sum(a.to(torch.uint8) for a in arriving)
    accepted = (grid == C.EMPTY) & (incoming == 1)
    new_grid = grid
    for arrive, (dr, dc) in zip(arriving, DIRECTIONS):
        arrive = arrive & accepted
        left = shift(arrive, -dr, -dc)
        new_grid = torch.where(left, torch.zeros_like(grid), new_grid)
        new_grid = torch.where(arrive, shift(grid, dr, dc), new_grid)
    return world._replace(grid=new_grid)


def angels_kill(world: World, rewards: Rewards):
    """Zombies next to an angel die. Returns ``(world, reward)``."""
    zombie = world.grid == C.ZOMBIE
    killed = zombie & neighbours(world.grid == C.ANGEL)
    grid = torch.where(killed, torch.zeros_like(world.grid), world.grid)
    reward = killed.flatten(1).sum(1) * rewards.zombie_killed_by_angel
    return world._replace(grid=grid), reward.float()


def zombie_touch(world: World, rewards: Rewards) -> torch.Tensor:
    """Each zombie next to the agent costs ``zombie_touch``: ``[B]`` reward."""
    touching = (world.grid == C.ZOMBIE) & neighbours(world.grid == C.AGENT)
    return touching.flatten(1).sum(1) * rewards.zombie_touch


def step(world: World, action: torch.Tensor, draws: torch.Tensor,
         rewards: Rewards, dynamics: Dynamics):
    """One full step of every env. Returns ``(world, reward)`` with reward ``[B]`` float."""
    world = tick_trees(world)
    world, act_reward = agent_act(world, action, rewards, dynamics)
    world = move_mobs(world, draws, dynamics)
    world, angel_reward = angels_kill(world, rewards)
    reward = act_reward + angel_reward + zombie_touch(world, rewards)
    return world, reward.clamp(-10.0, 10.0)


def binary_observation(world: World, out: torch.Tensor | None = None) -> torch.Tensor:
    """The 816 binary values of ``cells`` (planes then carried one-hot), as float32."""
    batch = world.grid.shape[0]
    codes = torch.arange(1, C.N_CODES, dtype=torch.uint8, device=world.grid.device)
    planes = world.grid.view(batch, 1, -1) == codes.view(1, -1, 1)
    blocks = torch.tensor(C.BLOCKS, dtype=torch.uint8, device=world.grid.device)
    carried = world.carried.view(batch, 1) == blocks.view(1, -1)
    return torch.cat([planes.view(batch, -1), carried], dim=1).float()

"""The game rules as pure batched tensor functions: ``world, action -> world, reward``.

Every function takes and returns whole batches and never branches on one env's
value: per-env choices are masks or small lookup tables. The plain-Python reference
in ``obelisk.env.reference`` implements the same rules one env at a time, and a
test checks that both agree cell for cell.

One step, in order: empty trees tick (and may fruit again), the agent acts, the
mobs move (all at once, each into a cell empty before the move that no other mob
wants; a random move into a wall or the edge is a stay), angels kill the zombies
next to them, the zombies left next to the agent touch it. The step reward is
clamped to [-10, 10]. Every env holds exactly one agent (tasks guarantee it).

Speed (batch 5000 on two CPU cores): the cells of the whole batch are one flat
uint8 vector, masks are uint8 0/1 (on CPU, uint8 arithmetic runs ~10x faster than
bool results of scalar compares or ``torch.where``), neighbours are offset views of
a zero-padded copy compared with per-direction tables that fold in the grid's edges,
the agent's action is one lookup in a table of its (action kind, carried block,
target cell) cases (``obelisk.env.tables``), the agent is found with a BLAS gemv, and few
intermediates are allocated. ``benchmarks/env_throughput.py`` measures it.
"""

from dataclasses import dataclass
from typing import NamedTuple

import torch

from obelisk.env import cells as C
from obelisk.env import randomness
from obelisk.env.tables import DIRECTIONS, OFFSETS, act_table, layout

# Random draws: one 15-bit int per cell and step. Bits 0-1: a random direction
# (a chasing zombie, which takes no random direction, reads bit 1 as the coin for
# the axis of a diagonal chase: 1 horizontal); bits 2-14: a 13-bit uniform that
# decides chase vs random move (zombie_chase_p in steps of 1/8192).
DRAW_HIGH = 1 << 15
CHASE_SHIFT = 2
CHASE_RESOLUTION = DRAW_HIGH >> CHASE_SHIFT

__all__ = [
    "DIRECTIONS",
    "Dynamics",
    "Rewards",
    "World",
    "agent_act",
    "agent_position",
    "angels_kill",
    "fruit_eaten",
    "mob_directions",
    "move_mobs",
    "sample_draws",
    "step",
    "step_counting_angel_kills",
    "tick_trees",
    "zombie_touch",
]
PAD = C.SIZE  # zeros around a flat batch, so that every neighbour view stays in bounds
U8 = torch.uint8
assert C.TREE == C.EMPTY_TREE - 1 and C.EMPTY == 0  # fruiting and killing are subtractions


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

    def __post_init__(self):
        if not 0 <= self.regrow_steps <= 255:  # the timers are uint8
            raise ValueError(f"regrow_steps must be in [0, 255], got {self.regrow_steps}")
        if not 0.0 <= self.zombie_chase_p <= 1.0:
            raise ValueError(f"zombie_chase_p must be in [0, 1], got {self.zombie_chase_p}")


class World(NamedTuple):
    grid: torch.Tensor  # [B, 9, 9] uint8 cell codes
    carried: torch.Tensor  # [B] uint8 cell code of the carried block, 0 for none
    regrow: torch.Tensor  # [B, 9, 9] uint8 steps until an empty tree fruits again


def sample_draws(generator: torch.Generator, batch: int, device=None) -> torch.Tensor:
    """All the randomness one step needs: ``[B, 9, 9]`` int16 in ``[0, 2**15)``, on ``device``
    (default: the generator's, the only one it can draw on).

    Two draws per 32-bit word of the generator (its low and high halves), half the
    cost of ``torch.randint``.
    """
    n = batch * C.N_CELLS
    words = randomness.random_words((n + 1) // 2, generator, generator.device if device is None else device)
    return (words.view(torch.int16)[:n] & (DRAW_HIGH - 1)).view(batch, C.SIZE, C.SIZE)


def is_code(x: torch.Tensor, code: int) -> torch.Tensor:
    """``x == code`` as uint8 0/1."""
    return torch.eq(x, code, out=torch.empty_like(x, dtype=U8))


def look(padded: torch.Tensor, offset: int, n: int) -> torch.Tensor:
    """The view whose cell ``i`` holds cell ``i + offset`` of the unpadded flat vector."""
    return padded[PAD + offset : PAD + offset + n]


def padded_empty(n: int, device) -> torch.Tensor:
    """A flat uint8 buffer of ``n`` cells plus zeroed pads; fill ``look(buffer, 0, n)``."""
    buffer = torch.empty(n + 2 * PAD, dtype=U8, device=device)
    buffer[:PAD] = 0
    buffer[-PAD:] = 0
    return buffer


def count_per_env(mask: torch.Tensor) -> torch.Tensor:
    """``[B]`` float32 sum of a flat uint8 mask over each env's cells (exact: at most 81). Summing the
    bytes beats a cast and a BLAS gemv, whose threading costs more than it saves at 81 columns."""
    return mask.view(-1, C.N_CELLS).sum(1, dtype=torch.float32)


def agent_position(grid: torch.Tensor) -> torch.Tensor:
    """Index ``row * 9 + col`` of the agent in each env, ``[B]`` int64."""
    is_agent = is_code(grid.reshape(grid.shape[0], C.N_CELLS), C.AGENT).float()
    return torch.mv(is_agent, layout(grid.shape[0], grid.device).cell_index).long()  # a BLAS gemv


def tick_trees(world: World) -> World:
    """Empty trees count down; those that reach zero bear fruit again."""
    grid, regrow = world.grid.reshape(-1), world.regrow.reshape(-1)
    empty_tree = is_code(grid, C.EMPTY_TREE)
    regrow = regrow - torch.clamp_max(regrow, 1).bitwise_and_(empty_tree)
    fruits = is_code(regrow, 0).bitwise_and_(empty_tree)
    grid = grid - fruits  # EMPTY_TREE - 1 is TREE
    return world._replace(grid=grid.view_as(world.grid), regrow=regrow.view_as(world.regrow))


def _agent_act(world: World, action: torch.Tensor, rewards: Rewards, dynamics: Dynamics, fresh: bool = False):
    """``agent_act``, plus the flat index of the agent afterwards. ``fresh``: the world's grid and
    timers are this step's own intermediates, written in place rather than copied."""
    batch, device = world.grid.shape[0], world.grid.device
    table = act_table(device, rewards, dynamics.regrow_steps)
    base = layout(batch, device).base
    here = agent_position(world.grid)
    # The target is the agent's own cell for a no-op or outside the grid: it then
    # reads AGENT, a case the table treats like a wall.
    there = table.target.index_select(0, here * C.N_ACTIONS + action) + base
    here = here + base
    grid, regrow = world.grid.reshape(-1), world.regrow.reshape(-1)
    if not fresh:
        grid, regrow = grid.clone(), regrow.clone()
    old = grid.index_select(0, there)
    case = table.kind_base.index_select(0, action) + (world.carried * C.N_CODES + old).long()
    outcome = table.outcome.index_select(0, case)  # target cell, own cell, carried, regrow keep, set
    grid.scatter_(0, there, outcome[:, 0])
    grid.scatter_(0, here, outcome[:, 1])  # after the target: outside, ``there`` is ``here``
    regrow.scatter_(0, there, regrow.index_select(0, there) * outcome[:, 3] + outcome[:, 4])
    moved = torch.where(outcome[:, 1] == C.EMPTY, there, here)
    world = World(grid.view_as(world.grid), outcome[:, 2].contiguous(), regrow.view_as(world.regrow))
    return world, table.reward.index_select(0, case), moved


def agent_act(world: World, action: torch.Tensor, rewards: Rewards, dynamics: Dynamics):
    """Apply the agent's action (``[B]`` int64 index). Returns ``(world, reward)``."""
    world, reward, _ = _agent_act(world, action, rewards, dynamics)
    return world, reward


def mob_directions(
    grid: torch.Tensor, draws: torch.Tensor, chase_p: float, agent: torch.Tensor | None = None
) -> torch.Tensor:
    """Each cell's intended direction (0-3, as ``DIRECTIONS``), ``[B, 9, 9]`` uint8.

    Zombies chase the agent with probability ``chase_p`` (along the row or the
    column that brings them closer; a coin picks when both do), otherwise they,
    like cows and angels, pick one of the four directions at random.
    ``agent``: the agent's ``[B]`` in-env index, if already known.
    """
    agent = agent_position(grid) if agent is None else agent
    draws = draws.reshape(-1)
    random_dir = draws.to(U8).bitwise_and_(3)  # narrowing keeps the low byte (a C cast)
    threshold = round(chase_p * CHASE_RESOLUTION) << CHASE_SHIFT  # compare whole draws
    chasing = torch.le(draws, threshold - 1, out=torch.empty_like(random_dir))
    chasing &= is_code(grid.reshape(-1), C.ZOMBIE)
    chase_table = layout(grid.shape[0], grid.device).chase
    chase = chase_table.index_select(0, agent).view(-1)
    chase >>= random_dir & 2  # the coin (bit 1) picks the table's bits 0-1 or 2-3
    chase &= 3
    chase -= random_dir
    chase *= chasing
    return chase.add_(random_dir).view_as(grid)


def _move(grid: torch.Tensor, direction: torch.Tensor) -> torch.Tensor:
    """Flat grid, zero-padded, after every mob's wish in ``direction`` is granted or refused."""
    n, device = grid.numel(), grid.device
    came = layout(n // C.N_CELLS, device).came
    wish = padded_empty(n, device)  # 0: no mob, k + 1: wants direction k
    torch.add(direction, 1, out=look(wish, 0, n))
    look(wish, 0, n).mul_(torch.lt(grid - C.ZOMBIE, 3, out=torch.empty_like(grid)))  # codes 2-4
    arrive = [torch.eq(look(wish, -off, n), came[k], out=torch.empty_like(grid)) for k, off in enumerate(OFFSETS)]
    wanted = arrive[0] + arrive[1]
    wanted += arrive[2]
    wanted += arrive[3]
    free = is_code(wanted, 1).bitwise_and_(is_code(grid, C.EMPTY))  # wanted by exactly one
    new = torch.nn.functional.pad(grid, (PAD, PAD))
    moved = padded_empty(n, device)  # the code that moved into each cell, from one direction
    for k, off in enumerate(OFFSETS):
        # ``new`` still holds each mover's code: a mover's cell changes only when it moves.
        torch.mul(arrive[k].bitwise_and_(free), look(new, -off, n), out=look(moved, 0, n))
        look(new, 0, n).add_(look(moved, 0, n)).sub_(look(moved, off, n))  # in, and out of its cell
    return new


def move_mobs(world: World, draws: torch.Tensor, dynamics: Dynamics) -> World:
    """All mobs move at once into cells empty before the move; a cell wanted by two takes neither."""
    direction = mob_directions(world.grid, draws, dynamics.zombie_chase_p)
    grid = _move(world.grid.reshape(-1), direction.reshape(-1))
    return world._replace(grid=look(grid, 0, world.grid.numel()).view_as(world.grid))


def _angels_kill(padded: torch.Tensor, n: int):
    """``angels_kill`` on a zero-padded flat grid; returns the flat grid and ``[B]`` kills."""
    angel = layout(n // C.N_CELLS, padded.device).angel
    grid = look(padded, 0, n)
    near = torch.eq(look(padded, OFFSETS[0], n), angel[0], out=torch.empty_like(grid))
    for k in range(1, len(OFFSETS)):
        near |= torch.eq(look(padded, OFFSETS[k], n), angel[k], out=torch.empty_like(grid))
    killed = near.bitwise_and_(is_code(grid, C.ZOMBIE))
    return torch.sub(grid, killed, alpha=C.ZOMBIE), count_per_env(killed)


def angels_kill(world: World, rewards: Rewards):
    """Zombies next to an angel die. Returns ``(world, reward)``."""
    grid, kills = _angels_kill(torch.nn.functional.pad(world.grid.reshape(-1), (PAD, PAD)), world.grid.numel())
    return world._replace(grid=grid.view_as(world.grid)), kills * rewards.zombie_killed_by_angel


def _touches(grid: torch.Tensor, agent: torch.Tensor) -> torch.Tensor:
    """Zombies next to the agent (flat index ``agent`` in the flat ``grid``), ``[B]`` int64."""
    lay = layout(agent.shape[0], grid.device)
    cells = lay.neighbour.index_select(0, agent - lay.base) + lay.base.view(-1, 1)
    return (grid.take(cells) == C.ZOMBIE).sum(1)  # [B, 4] neighbours, the own cell if outside


def fruit_eaten(world: World, regrow_steps: int) -> torch.Tensor:
    """``[B]`` float: fruit eaten in the step that led to ``world``. A harvest sets the tree's
    timer to ``regrow_steps`` after the step's tick, so no other empty tree holds it then
    (comparing the grids before and after would miss a tree that fruits and is eaten in one step)."""
    eaten = is_code(world.grid.reshape(-1), C.EMPTY_TREE).bitwise_and_(is_code(world.regrow.reshape(-1), regrow_steps))
    return count_per_env(eaten)


def zombie_touch(world: World, rewards: Rewards) -> torch.Tensor:
    """Each zombie next to the agent costs ``zombie_touch``: ``[B]`` reward."""
    agent = agent_position(world.grid) + layout(world.grid.shape[0], world.grid.device).base
    return _touches(world.grid.reshape(-1), agent) * rewards.zombie_touch


def step(world: World, action: torch.Tensor, draws: torch.Tensor, rewards: Rewards, dynamics: Dynamics):
    """One full step of every env. Returns ``(world, reward)`` with reward ``[B]`` float."""
    world, reward, _ = step_counting_angel_kills(world, action, draws, rewards, dynamics)
    return world, reward


def step_counting_angel_kills(
    world: World, action: torch.Tensor, draws: torch.Tensor, rewards: Rewards, dynamics: Dynamics
):
    """``step``, also returning the ``[B]`` float count of zombies the angels killed in it."""
    world = tick_trees(world)  # new tensors: the action writes into them
    world, reward, agent = _agent_act(world, action, rewards, dynamics, fresh=True)
    base = layout(world.grid.shape[0], world.grid.device).base
    direction = mob_directions(world.grid, draws, dynamics.zombie_chase_p, agent - base)
    padded = _move(world.grid.reshape(-1), direction.reshape(-1))
    grid, kills = _angels_kill(padded, world.grid.numel())
    reward = reward + kills * rewards.zombie_killed_by_angel + _touches(grid, agent) * rewards.zombie_touch
    return world._replace(grid=grid.view_as(world.grid)), reward.clamp_(-10.0, 10.0), kills

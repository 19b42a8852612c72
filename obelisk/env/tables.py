"""Constant lookup tables of the batched rules, built once per batch size and device.

``act_case`` spells out the agent's action rules for one (action kind, carried block,
target cell) case; ``act_table`` tabulates all 3 x 11 x 11 cases, so that
``rules.agent_act`` is a few gathers. ``layout`` holds the flat-grid tables: where each
env starts, per-direction "expected neighbour" vectors that fold the grid's edges into
one compare, the zombies' chase directions and the agent's neighbours.

>>> from obelisk.env.rules import Rewards
>>> act_case(MOVE, C.EMPTY, C.KILLER, Rewards(), regrow_steps=10)  # picks the killer
(1, 0, 8, 1, 0, 0.0)
>>> act_case(DROP, C.KILLER, C.COW, Rewards(), regrow_steps=10)  # kills the cow
(0, 1, 0, 0, 0, 1.0)
>>> layout(2, torch.device("cpu")).came[0].shape  # one byte per cell of the batch
torch.Size([162])
"""

import functools
from typing import NamedTuple

import torch

from obelisk.env import cells as C

NOOP, MOVE, DROP = 0, 1, 2
ACTION_KIND = (NOOP,) + (MOVE,) * 4 + (DROP,) * 4
# Mob directions in the order up, down, left, right, as (dr, dc) and as flat offsets.
DIRECTIONS = ((-1, 0), (1, 0), (0, -1), (0, 1))
OFFSETS = tuple(dr * C.SIZE + dc for dr, dc in DIRECTIONS)
OPPOSITE = (1, 0, 3, 2)
NEVER = 255  # a code no cell holds: an "expected" value that never matches


class ActTable(NamedTuple):
    target: torch.Tensor  # [81 * 9] int64: in-env target cell of (agent cell, action); own if outside
    kind_base: torch.Tensor  # [9] int64: first case of each action's kind (NOOP, MOVE, DROP)
    outcome: torch.Tensor  # [3 * 11 * 11, 5] uint8: target cell, own cell, carried, regrow keep, set
    reward: torch.Tensor  # [3 * 11 * 11] float32


class Layout(NamedTuple):
    base: torch.Tensor  # [B] int64 flat index of each env's first cell
    came: tuple  # per direction k, [N] uint8: k + 1 where a mob can come in moving k, else NEVER
    angel: tuple  # per direction k, [N] uint8: ANGEL where the neighbour k is inside, else NEVER
    chase: torch.Tensor  # [81 agent cells, 81 cells] uint8: chase direction, bits 0-1 / 2-3 by coin
    neighbour: torch.Tensor  # [81, 4] int64 in-env index of each neighbour (the cell if outside)
    cell_index: torch.Tensor  # [81] float32 0..80, to find the agent with a gemv
    plane_codes: torch.Tensor  # [10] float32 cell codes 1..10 of the observation planes
    carried_rows: torch.Tensor  # [11, 6] float32: the carried one-hot of each cell code


def act_case(kind: int, carried: int, target: int, rewards, regrow_steps: int) -> tuple:
    """``(new target cell, new own cell, new carried, keep target regrow (0/1), regrow set, reward)``.

    A no-op or a refused action writes the target back unchanged. For a no-op or a
    target outside the grid the target index is the agent's own cell: the target
    reads AGENT, nothing happens (like a wall), and the own cell, written last, stays AGENT.
    """
    if kind == MOVE:
        if target == C.EMPTY:
            return C.AGENT, C.EMPTY, carried, 1, 0, 0.0
        if target in (C.PICKABLE, C.KILLER) and carried == C.EMPTY:
            return C.AGENT, C.EMPTY, target, 1, 0, 0.0
        if target == C.TREE:  # harvest: the agent stays, the tree waits to fruit again
            return C.EMPTY_TREE, C.AGENT, carried, 0, regrow_steps, rewards.fruit
    if kind == DROP:
        if carried != C.EMPTY and target == C.EMPTY:
            return carried, C.AGENT, C.EMPTY, 1, 0, 0.0
        if carried == C.KILLER and target in C.KILLABLE:  # the killer is used up
            reward = {C.ZOMBIE: rewards.zombie_killed, C.COW: rewards.cow_killed}.get(target, 0.0)
            return C.EMPTY, C.AGENT, C.EMPTY, 0, 0, reward
    return target, C.AGENT, carried, 1, 0, 0.0


def in_grid(r: int, c: int) -> bool:
    return 0 <= r < C.SIZE and 0 <= c < C.SIZE


def _targets() -> list[int]:
    targets = []
    for cell in range(C.N_CELLS):
        row, col = divmod(cell, C.SIZE)
        for dr, dc in zip(C.ACTION_DR, C.ACTION_DC):
            r, c = row + dr, col + dc
            targets.append(r * C.SIZE + c if in_grid(r, c) else cell)
    return targets


@functools.lru_cache(maxsize=32)
def act_table(device: torch.device, rewards, regrow_steps: int) -> ActTable:
    cases = [
        act_case(kind, carried, target, rewards, regrow_steps)
        for kind in (NOOP, MOVE, DROP)
        for carried in range(C.N_CODES)
        for target in range(C.N_CODES)
    ]
    return ActTable(
        target=torch.tensor(_targets(), device=device),
        kind_base=torch.tensor(ACTION_KIND, device=device) * C.N_CODES * C.N_CODES,
        outcome=torch.tensor([case[:5] for case in cases], dtype=torch.uint8, device=device),
        reward=torch.tensor([case[5] for case in cases], dtype=torch.float32, device=device),
    )


def chase_dir(agent: int, cell: int, horizontal_first: bool) -> int:
    """The direction that brings a zombie at ``cell`` closer to the agent (in-env indices)."""
    (ar, ac), (r, c) = divmod(agent, C.SIZE), divmod(cell, C.SIZE)
    if ac != c and (ar == r or horizontal_first):
        return 3 if ac > c else 2
    return 1 if ar > r else 0


@functools.lru_cache(maxsize=8)
def layout(batch: int, device: torch.device) -> Layout:
    cells = [divmod(i, C.SIZE) for i in range(C.N_CELLS)]
    inside = [[in_grid(r + dr, c + dc) for r, c in cells] for dr, dc in DIRECTIONS]
    tile = lambda values: torch.tensor(values, dtype=torch.uint8, device=device).repeat(batch)  # noqa: E731
    chase = [[chase_dir(a, i, False) | chase_dir(a, i, True) << 2 for i in range(C.N_CELLS)] for a in range(C.N_CELLS)]
    neighbour = [
        [(r + dr) * C.SIZE + c + dc if in_grid(r + dr, c + dc) else r * C.SIZE + c for dr, dc in DIRECTIONS]
        for r, c in cells
    ]
    return Layout(
        base=torch.arange(batch, device=device) * C.N_CELLS,
        came=tuple(tile([k + 1 if ok else NEVER for ok in inside[OPPOSITE[k]]]) for k in range(4)),
        angel=tuple(tile([C.ANGEL if ok else NEVER for ok in inside[k]]) for k in range(4)),
        chase=torch.tensor(chase, dtype=torch.uint8, device=device),
        neighbour=torch.tensor(neighbour, device=device),
        cell_index=torch.arange(C.N_CELLS, dtype=torch.float32, device=device),
        plane_codes=torch.arange(1, C.N_CODES, dtype=torch.float32, device=device),
        carried_rows=torch.tensor(
            [[float(code == block) for block in C.BLOCKS] for code in range(C.N_CODES)], device=device
        ),
    )

"""What the agent sees of a world: the one-hot planes of its cells and the carried block.

The 816 binary values (layout in ``cells``) head the 837-value agent input
(``obelisk.env.agent_input``); the world model's autoencoder reconstructs them.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> world = GridWorldEnv([test_task()]).world
>>> obs = binary_observation(world)
>>> obs.shape, int(obs.sum())  # one plane set per non-empty cell, and no block carried
(torch.Size([1, 816]), 26)
"""

import torch

from obelisk.env import cells as C
from obelisk.env.rules import World
from obelisk.env.tables import layout


def binary_planes(grid: torch.Tensor, out: torch.Tensor) -> torch.Tensor:
    """Fill ``out`` (``[B, 810]`` float32, may be a view) with the one-hot planes of cell codes 1..10."""
    batch = grid.shape[0]
    codes = layout(batch, grid.device).plane_codes
    planes = out.view(batch, C.N_PLANES, C.N_CELLS)
    # float == float into float runs vectorised; uint8 compares into float do not.
    return torch.eq(grid.reshape(batch, 1, C.N_CELLS).float(), codes.view(1, -1, 1), out=planes)


def carried_one_hot(carried: torch.Tensor) -> torch.Tensor:
    """``[B, 6]`` float32 one-hot of the carried block over ``cells.BLOCKS`` (zeros for none)."""
    return layout(carried.shape[0], carried.device).carried_rows.index_select(0, carried.long())


def binary_observation(world: World, out: torch.Tensor | None = None) -> torch.Tensor:
    """The 816 binary values of ``cells`` (planes then carried one-hot), float32 ``[B, 816]``.

    ``out``: a ``[B, 816]`` float32 tensor (or view, e.g. the head of the agent input) to fill.
    """
    batch = world.grid.shape[0]
    if out is None:
        out = torch.empty(batch, C.BINARY_SIZE, device=world.grid.device)
    binary_planes(world.grid, out[:, : C.CARRIED_SLICE.start])
    out[:, C.CARRIED_SLICE] = carried_one_hot(world.carried)
    return out

"""An agent-centred view of the grid, a fixed (weightless) encoder before the agent's LSTM.

The env's 837-value input stays the paper's (allocentric 9x9 planes). An LSTM reading it
flat must learn every "thing next to me" relation once per cell; re-centred on the agent,
"killer just below me" is one input whatever the agent's position. The view is a
``(2 * radius + 1)``-wide window of the 9 non-agent planes around the agent; cells off the
world read as stone (the edge acts as a wall). ``radius=8`` sees the whole world from
anywhere. The carried block and the 21 non-grid inputs follow unchanged.

>>> import torch
>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> obs = GridWorldEnv([test_task()]).reset()["observation"]
>>> view = EgocentricView(radius=1)
>>> view(obs).shape  # 9 planes x 3 x 3, then 6 carried + 21 others
torch.Size([1, 108])
>>> killer = 6  # plane 6 of the 9 (zombie, cow, angel, stone, diggable, pickable, killer, ...)
>>> view(obs)[0, :81].view(9, 3, 3)[killer].tolist()  # the killer is just below the agent
[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
"""

import torch
from torch import nn

from obelisk.env import cells as C

STONE_PLANE = C.STONE - C.ZOMBIE  # index among the 9 non-agent planes


class EgocentricView(nn.Module):
    """``[..., 837]`` agent input -> ``[..., 9 * (2r+1)**2 + 27]``, re-centred on the agent."""

    def __init__(self, radius: int = 8):
        super().__init__()
        if not 1 <= radius <= C.SIZE - 1:
            raise ValueError(f"agent.net.egocentric_radius={radius}: must be 1 to {C.SIZE - 1}")
        self.radius, width = radius, 2 * radius + 1
        self.padded_side = C.SIZE + 2 * radius
        rows, cols = torch.meshgrid(torch.arange(width), torch.arange(width), indexing="ij")
        # Flat index in the padded grid of window cell (i, j) for an agent at (0, 0).
        self.register_buffer("window", (rows * self.padded_side + cols).flatten(), persistent=False)
        self.out_size = (C.N_PLANES - 1) * width * width + (C.OBS_SIZE - C.N_PLANES * C.N_CELLS)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        lead, flat = obs.shape[:-1], obs.reshape(-1, obs.shape[-1])
        planes = flat[:, : C.N_PLANES * C.N_CELLS].view(-1, C.N_PLANES, C.SIZE, C.SIZE)
        agent_cell = planes[:, 0].flatten(1).argmax(1)  # 0 if the agent plane is blank
        row, col = agent_cell // C.SIZE, agent_cell % C.SIZE
        others = nn.functional.pad(planes[:, 1:], (self.radius,) * 4)
        others[:, STONE_PLANE] = nn.functional.pad(planes[:, 1 + STONE_PLANE], (self.radius,) * 4, value=1.0)
        index = (row * self.padded_side + col)[:, None] + self.window  # [N, width**2]
        view = others.flatten(2).gather(2, index[:, None].expand(-1, others.shape[1], -1))
        rest = flat[:, C.N_PLANES * C.N_CELLS :]
        return torch.cat([view.flatten(1), rest], dim=1).view(*lead, -1)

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
        self.radius = radius
        # One gather per input: for each agent cell, the input index of every output value.
        self.register_buffer("index", self.index_table(radius), persistent=False)
        self.out_size = self.index.shape[1]

    @staticmethod
    def index_table(radius: int) -> torch.Tensor:
        """``[81, out_size]``: for an agent on cell ``a``, output ``k`` is input ``index[a, k]`` of the
        input extended by a 0 (``OBS_SIZE``) and a 1 (``OBS_SIZE + 1``), which off-world cells read."""
        offsets = torch.arange(-radius, radius + 1)
        agent_row, agent_col = torch.arange(C.N_CELLS) // C.SIZE, torch.arange(C.N_CELLS) % C.SIZE
        rows = agent_row[:, None, None] + offsets[None, :, None]  # [81, width, 1]
        cols = agent_col[:, None, None] + offsets[None, None, :]  # [81, 1, width]
        inside = (rows >= 0) & (rows < C.SIZE) & (cols >= 0) & (cols < C.SIZE)
        cell = (rows * C.SIZE + cols).clamp(0, C.N_CELLS - 1)
        planes = []
        for plane in range(C.N_PLANES - 1):  # the 9 non-agent planes; the agent plane is plane 0
            off_world = C.OBS_SIZE + 1 if plane == STONE_PLANE else C.OBS_SIZE
            planes.append(torch.where(inside, (1 + plane) * C.N_CELLS + cell, off_world).flatten(1))
        rest = torch.arange(C.N_PLANES * C.N_CELLS, C.OBS_SIZE).expand(C.N_CELLS, -1)
        return torch.cat([*planes, rest], dim=1)

    def forward(self, obs: torch.Tensor) -> torch.Tensor:
        lead, flat = obs.shape[:-1], obs.reshape(-1, obs.shape[-1])
        agent_cell = flat[:, : C.N_CELLS].argmax(1)  # 0 if the agent plane is blank
        constants = torch.tensor([0.0, 1.0], dtype=flat.dtype, device=flat.device).expand(flat.shape[0], 2)
        extended = torch.cat([flat, constants], dim=1)
        return extended.gather(1, self.index[agent_cell]).view(*lead, -1)

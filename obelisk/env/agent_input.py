"""The step output every env with the gridworld's specs returns, built in one place.

The simulator (``GridWorldEnv``) and the imagined envs of ``obelisk.worldmodel``
share this, so that the 837-value agent input (layout in ``cells``) is filled
identically whether the binary observation is true or predicted.

>>> import torch
>>> out = env_output(torch.zeros(2, 816), torch.ones(2), torch.tensor([0, 3]),
...                  t=torch.tensor([1, 30]), max_steps=30)
>>> out["observation"].shape, out["done"].view(-1).tolist()
(torch.Size([2, 837]), [False, True])
"""

import torch
from tensordict import TensorDict

from obelisk.env import cells as C


def agent_input(binary_obs: torch.Tensor, reward: torch.Tensor, action: torch.Tensor,
                t: torch.Tensor, max_steps: int, after_step: bool = True) -> torch.Tensor:
    """The ``[B, 837]`` agent input from the ``[B, 816]`` binary obs, ``[B]`` reward and action index.

    ``after_step=False`` (a reset) leaves the previous-action one-hot at zero.
    """
    batch = binary_obs.shape[0]
    obs = torch.zeros(batch, C.OBS_SIZE, device=binary_obs.device)
    obs[:, :C.BINARY_SIZE] = binary_obs
    obs[:, C.PREV_REWARD] = reward
    obs[:, C.PREV_ACTION] = torch.nn.functional.one_hot(action, C.N_ACTIONS).float() \
        if after_step else 0.0
    obs[:, C.TIME_FRACTION] = t.float() / max_steps
    obs[:, C.LAST_TRIAL] = 1.0  # a bare env is one real trial; the thinking wrapper rewrites it
    obs[:, C.END_OF_TRIAL] = (t >= max_steps).float()
    return obs


def env_output(binary_obs: torch.Tensor, reward: torch.Tensor, action: torch.Tensor,
               t: torch.Tensor, max_steps: int, with_reward: bool = True) -> TensorDict:
    """Observation, binary_obs, done flags (truncated after ``max_steps``) and, after a step, reward."""
    batch = binary_obs.shape[0]
    obs = agent_input(binary_obs, reward, action, t, max_steps, after_step=with_reward)
    done = (t >= max_steps).view(batch, 1)
    out = {"observation": obs, "binary_obs": obs[:, :C.BINARY_SIZE],
           "done": done, "terminated": torch.zeros_like(done), "truncated": done.clone()}
    if with_reward:
        out["reward"] = reward.view(batch, 1)
    return TensorDict(out, batch_size=torch.Size([batch]), device=binary_obs.device)

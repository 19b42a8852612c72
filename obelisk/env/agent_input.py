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

import functools

import torch
from tensordict import TensorDict

from obelisk.env import cells as C


FIELDS = slice(C.BINARY_SIZE, C.OBS_SIZE)  # the agent input after the binary observation
NO_ACTION = C.N_ACTIONS  # the row of ``field_rows`` for a reset: no previous action


@functools.lru_cache(maxsize=8)
def field_rows(device: torch.device) -> torch.Tensor:
    """``[10, 21]``: the constant part of the fields after each previous action (row 9: none)."""
    rows = torch.zeros(C.N_ACTIONS + 1, C.OBS_SIZE, device=device)
    rows[torch.arange(C.N_ACTIONS), torch.arange(C.PREV_ACTION.start, C.PREV_ACTION.stop)] = 1.0
    rows[:, C.LAST_TRIAL] = 1.0  # a bare env is one real trial; the thinking wrapper rewrites it
    return rows[:, FIELDS].contiguous()


def agent_fields(
    reward: torch.Tensor, action: torch.Tensor, t: torch.Tensor, max_steps: int, after_step: bool = True
) -> torch.Tensor:
    """The ``[B, 21]`` fields ``[816, 837)`` of the agent input (layout in ``cells``).

    One row gather gives the action one-hot and the constants (contiguous rows: much
    faster than writing strided columns); then the three per-env numbers.
    ``after_step=False`` (a reset) leaves the previous-action one-hot at zero.
    """
    if not after_step:
        action = torch.full_like(t, NO_ACTION)
    fields = field_rows(reward.device).index_select(0, action)
    at = lambda index: index - C.BINARY_SIZE  # noqa: E731
    fields[:, at(C.PREV_REWARD)] = reward
    torch.div(t, max_steps, out=fields[:, at(C.TIME_FRACTION)])
    torch.eq(t, max_steps - 1, out=fields[:, at(C.END_OF_TRIAL)])  # before the last action, as ThinkingEnv
    return fields


def agent_input(
    binary_obs: torch.Tensor,
    reward: torch.Tensor,
    action: torch.Tensor,
    t: torch.Tensor,
    max_steps: int,
    after_step: bool = True,
) -> torch.Tensor:
    """The ``[B, 837]`` agent input from the ``[B, 816]`` binary obs, ``[B]`` reward and action index.

    ``after_step=False`` (a reset) leaves the previous-action one-hot at zero.
    """
    obs = torch.empty(binary_obs.shape[0], C.OBS_SIZE, device=binary_obs.device)
    obs[:, : C.BINARY_SIZE] = binary_obs
    obs[:, FIELDS] = agent_fields(reward, action, t, max_steps, after_step)
    return obs


def step_output(
    obs: torch.Tensor, reward: torch.Tensor, t: torch.Tensor, max_steps: int, with_reward: bool = True
) -> TensorDict:
    """The TensorDict of a full ``[B, 837]`` agent input: observation, binary_obs, done flags, reward."""
    batch = obs.shape[0]
    done = (t >= max_steps).view(batch, 1)
    out = {
        "observation": obs,
        "binary_obs": obs[:, : C.BINARY_SIZE],
        "done": done,
        "terminated": torch.zeros_like(done),
        "truncated": done.clone(),
    }
    if with_reward:
        out["reward"] = reward.view(batch, 1)
    return TensorDict(out, batch_size=torch.Size([batch]), device=obs.device)


def env_output(
    binary_obs: torch.Tensor,
    reward: torch.Tensor,
    action: torch.Tensor,
    t: torch.Tensor,
    max_steps: int,
    with_reward: bool = True,
) -> TensorDict:
    """Observation, binary_obs, done flags (truncated after ``max_steps``) and, after a step, reward."""
    obs = agent_input(binary_obs, reward, action, t, max_steps, after_step=with_reward)
    return step_output(obs, reward, t, max_steps, with_reward)

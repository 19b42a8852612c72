"""World-model training data: whole trials of (s_t, a_t, r_t) played by any TorchRL policy.

A trial is ``trial_steps`` consecutive steps; P's LSTM is reset at each trial start.
Observations are stored once per time step as bool (s_0 .. s_L), so s_t+1 of a step is
``obs[:, t + 1]``, at a quarter of float32's memory.

The withheld combination is checked on every batch, on the data itself: the binary
observation at every trial start (grid planes and carried block) must not hold all the
withheld elements. Elements never appear during a trial (nothing spawns), so a clean start
means a clean trial.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import Task
>>> env = GridWorldEnv([Task.from_ascii("@.C.T....\\n" + ".........\\n" * 8)], replicas=2,
...                    max_steps=5)
>>> data = collect_transitions(env, None, n_episodes=4, withheld=("zombie", "angel", "killer"))
>>> data.obs.shape, data.action.shape, data.n_transitions
(torch.Size([4, 6, 816]), torch.Size([4, 5]), 20)
"""

from collections.abc import Sequence
from dataclasses import dataclass, fields

import torch
from tensordict.nn import TensorDictModuleBase

from obelisk.env import cells as C
from obelisk.env.gridworld import WithheldTaskError, as_combinations


@dataclass
class TrialData:
    """``n`` trials of ``L`` steps.

    obs: ``[n, L + 1, 816]`` bool, s_0 .. s_L. action: ``[n, L]`` int64 index.
    reward: ``[n, L]`` float32, r_t of the step s_t -> s_t+1. episode, trial: ``[n]`` int64,
    the episode a trial belongs to and its rank in it (0 = the episode's first trial).
    """

    obs: torch.Tensor
    action: torch.Tensor
    reward: torch.Tensor
    episode: torch.Tensor
    trial: torch.Tensor

    def __len__(self) -> int:
        return self.obs.shape[0]

    @property
    def trial_steps(self) -> int:
        return self.action.shape[1]

    @property
    def n_transitions(self) -> int:
        return self.action.numel()

    def transitions(self, trial_index: torch.Tensor, step_index: torch.Tensor, device=None):
        """Float ``(s_t, a_t, r_t, s_t+1)`` for the given (trial, step) pairs, on ``device``."""
        pick = lambda x: x[trial_index, step_index].to(device)  # noqa: E731
        return (
            pick(self.obs).float(),
            pick(self.action),
            pick(self.reward),
            self.obs[trial_index, step_index + 1].to(device).float(),
        )

    def trials(self, index: torch.Tensor, device=None):
        """Float sequences ``(obs [b, L+1, 816], action [b, L], reward [b, L])`` of whole trials."""
        return (self.obs[index].to(device).float(), self.action[index].to(device), self.reward[index].to(device))

    def subset(self, index) -> "TrialData":
        return TrialData(*(getattr(self, f.name)[index] for f in fields(self)))

    def to(self, device) -> "TrialData":
        return TrialData(*(getattr(self, f.name).to(device) for f in fields(self)))

    @staticmethod
    def cat(parts: Sequence["TrialData"]) -> "TrialData":
        return TrialData(*(torch.cat([getattr(p, f.name) for p in parts]) for f in fields(TrialData)))


def elements_present(binary_obs: torch.Tensor) -> dict[str, torch.Tensor]:
    """``{element name: [B] bool}`` from binary observations (grid planes and carried block)."""
    planes = binary_obs[..., : C.N_PLANES * C.N_CELLS].reshape(*binary_obs.shape[:-1], C.N_PLANES, C.N_CELLS) > 0.5
    present = {name: planes[..., code - 1, :].any(-1) for code, name in C.NAMES.items()}
    carried = binary_obs[..., C.CARRIED_SLICE] > 0.5
    for i, code in enumerate(C.BLOCKS):
        present[C.NAMES[code]] = present[C.NAMES[code]] | carried[..., i]
    return present


def check_no_withheld(start_obs: torch.Tensor, withheld) -> None:
    """Raise WithheldTaskError if any start observation holds every withheld element (of one
    combination, or of any of a list of them)."""
    combos = as_combinations(withheld)
    if not combos:
        return
    present = elements_present(start_obs)
    for combo in combos:
        all_there = torch.stack([present[name] for name in combo]).all(0)
        if all_there.any():
            raise WithheldTaskError(
                f"{int(all_there.sum())} trial start(s) in the world-model data contain the withheld "
                f"combination {'+'.join(combo)}; training data must not"
            )


def _split_trials(roll, trial_steps: int, drop_last_step: bool, reward_key):
    """``[B, T]`` rollout -> per-trial obs/action/reward ``[B * T / L, ...]`` (time-major trials)."""
    batch, steps = roll.batch_size
    if steps % trial_steps:
        raise ValueError(f"a rollout of {steps} steps is not a whole number of {trial_steps}-step trials")
    n = steps // trial_steps
    split = lambda x: x.reshape(batch, n, trial_steps, *x.shape[2:])  # noqa: E731
    obs, nxt = split(roll["binary_obs"]), split(roll["next", "binary_obs"])
    action, reward = split(roll["action"].to(torch.uint8).argmax(-1)), split(roll[reward_key])
    if not torch.equal(nxt[:, :, :-1], obs[:, :, 1:]):
        raise ValueError(
            "the env was reset inside a trial (next binary_obs differs from the "
            "following step's): trial_steps does not match the env's trials"
        )
    last = trial_steps - 1 if drop_last_step else trial_steps
    states = torch.cat([obs[:, :, :last], nxt[:, :, last - 1 : last]], dim=2)
    flat = lambda x: x.reshape(batch * n, *x.shape[2:])  # noqa: E731
    return (flat(states > 0.5), flat(action[:, :, :last]), flat(reward[:, :, :last, 0].float()), n)


@torch.no_grad()
def collect_transitions(
    env,
    policy: TensorDictModuleBase | None,
    n_episodes: int,
    *,
    withheld: Sequence[str] | None,
    episode_steps: int | None = None,
    trial_steps: int | None = None,
    drop_last_step: bool = False,
    reward_key=("next", "reward"),
) -> TrialData:
    """Play at least ``n_episodes`` episodes (whole env batches) and keep exactly ``n_episodes``.

    Args:
        env: a ``GridWorldEnv`` or any env with its keys (e.g. a ``ThinkingEnv``).
        policy: a TorchRL policy (None: uniform random actions).
        withheld: element names no trial start may hold all of (None: no check, e.g. test tasks).
        episode_steps: steps per episode (default ``env.total_steps``, else ``env.max_steps``).
        trial_steps: steps per trial (default ``env.trial_steps``, else ``episode_steps``).
        drop_last_step: drop each trial's last step, for envs whose ``("next", "binary_obs")``
            there is already the next trial's start rather than the true successor.
        reward_key: the transition's true reward (a ``ThinkingEnv``: ``("next", "true_reward")``).
    """
    episode_steps = episode_steps or getattr(env, "total_steps", None) or env.max_steps
    trial_steps = trial_steps or getattr(env, "trial_steps", None) or episode_steps
    batch = env.batch_size[0]
    parts, done = [], 0
    while done < n_episodes:
        roll = env.rollout(episode_steps, policy, auto_reset=True, break_when_any_done=False)
        obs, action, reward, per_episode = _split_trials(roll, trial_steps, drop_last_step, reward_key)
        check_no_withheld(obs[:, 0].float(), withheld)  # every batch, on the data itself
        episode = torch.arange(done, done + batch).repeat_interleave(per_episode)
        rank = torch.arange(per_episode).repeat(batch)
        parts.append(TrialData(obs.cpu(), action.cpu(), reward.cpu(), episode, rank))
        done += batch
    data = TrialData.cat(parts)
    return data.subset(data.episode < n_episodes)

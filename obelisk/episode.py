"""The episode core: play one fixed-length episode, and evaluate an agent on a map.

``play_episode`` is TorchRL's step / ``step_mdp`` loop keeping only the keys asked for:
``EnvBase.rollout`` stacks every key of every step, root and ``next``, which at a batch of
5000 and 120 steps is gigabytes of duplicated observations. ``evaluate`` is the one code
path behind training-time evaluation, ``stage=evaluate`` and the benchmark; ``thinking_env``
is the one builder of thinking envs from a ``ThinkingConfig``, research probes included.
"""

import torch
from tensordict import TensorDictBase
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

from obelisk import fast_episode
from obelisk.env import GridWorldEnv
from obelisk.research.outcomes import OutcomeRecorder
from obelisk.research.probes import probed_thinking_env
from obelisk.schema import ThinkingConfig
from obelisk.tasks import Task, test_task
from obelisk.tasks.families.family import Family
from obelisk.thinking import ThinkingEnv, make_thinking_env

# What the A2C loss reads (``embed`` with its graph when the episode is played with gradients).
LOSS_KEYS = (
    "observation",
    "embed",
    "action",
    "is_init",
    "recurrent_state_h",
    "recurrent_state_c",
    ("next", "reward"),
    ("next", "done"),
    ("next", "terminated"),
    ("next", "truncated"),
    ("next", "trial_return"),
    ("next", "trial_door_open"),
    ("next", "perceived_reward"),
)
SUMMARY_KEYS = (("next", "trial_return"), ("next", "trial_door_open"))


def play_episode(
    env: EnvBase, policy, n_steps: int, keep=LOSS_KEYS, exploration=ExplorationType.RANDOM, grad: bool = False
) -> TensorDictBase:
    """``[B, n_steps]`` tensordict of the ``keep`` keys of an episode from ``env.reset()``.

    ``grad=True`` keeps the policy's autograd graph (a loss can then backpropagate
    through the whole episode without re-running the network).
    """
    steps = []
    with set_exploration_type(exploration), torch.set_grad_enabled(grad):
        td = env.reset()
        for _ in range(n_steps):
            td = env.step(policy(td))
            steps.append(td.select(*keep))
            td = step_mdp(td, keep_other=True, exclude_action=False)
    return torch.stack(steps, dim=len(env.batch_size))


def play(
    env: EnvBase,
    agent,
    n_steps: int,
    keep=LOSS_KEYS,
    exploration=ExplorationType.RANDOM,
    grad: bool = False,
    fast: bool = True,
) -> TensorDictBase:
    """``play_episode`` with ``agent.policy``, or the same episode on plain tensors
    (``obelisk.fast_episode``) when ``fast`` and that path plays this env and agent."""
    if fast and fast_episode.supports(env, agent, keep, exploration):
        with set_exploration_type(exploration):
            return fast_episode.play_fast(env, agent, n_steps, keep, grad)
    return play_episode(env, agent.policy, n_steps, keep, exploration, grad)


# How the agent picks its actions: ``sample`` from its policy (as in training, the default) or
# take its ``mode``, the most likely action (a diagnostic: how much of a miss is sampling noise).
EXPLORATION = {"sample": ExplorationType.RANDOM, "mode": ExplorationType.MODE}


def thinking_env(
    real: GridWorldEnv, thinking: ThinkingConfig, seed: int, worldmodel=None, decoy_shift: int = 0
) -> ThinkingEnv:
    """The ThinkingEnv over ``real`` that ``thinking`` describes: training, evaluation and
    ``watch`` all build theirs here, so each honours every option the same way."""
    if thinking.probes.active():
        return probed_thinking_env(real, thinking, seed, decoy_shift)
    return make_thinking_env(real, thinking, seed, worldmodel)


def label(thinking: ThinkingConfig) -> str:
    """A short name of how ``thinking`` thinks, for tables: ``simulator+blank``, ``simulator+plan:kill``."""
    probes = thinking.probes
    return (
        thinking.mode
        + ("+blank" if thinking.blank else "")
        + ("+hidden_rewards" if thinking.hide_imagined_rewards else "")
        + ("+decoy" if probes.decoy else "")
        + ("" if thinking.reveal_real_trial else "+unrevealed")
        + (f"+plan:{probes.plan}" if probes.plan else "")
        + (f"+hide:{','.join(probes.hide)}" if probes.hide else "")
    )


@torch.no_grad()
def run_episode(agent, env, seed: int, actions: str = "sample", fast: bool = True):
    """One full episode of every env, the agent's actions picked as ``actions`` says; the final
    step's data (``fast``: on plain tensors where ``obelisk.fast_episode`` can)."""
    if actions not in EXPLORATION:
        raise ValueError(f"eval.actions={actions!r}: must be one of {', '.join(EXPLORATION)}")
    torch.manual_seed(seed)
    env.set_seed(seed)
    episode = play(
        agent.wrap_env(env), agent, env.total_steps, keep=SUMMARY_KEYS, exploration=EXPLORATION[actions], fast=fast
    )
    return episode["next"][:, -1]


def evaluate(
    agent,
    env_cfg: dict,
    thinking: ThinkingConfig,
    n_envs: int,
    seed: int,
    task: Task | list[Task] | None = None,
    worldmodel=None,
    device="cpu",
    actions: str = "sample",
    fast: bool = True,
    family: Family | None = None,
) -> dict:
    """Run ``n_envs`` copies of ``task`` (default: the test task, randomly flipped) once
    (``fast``: on plain tensors where ``obelisk.fast_episode`` can).

    ``task`` may be a list (a training pool, a benchmark split): ``n_envs // len(task)`` copies
    of each. With a benchmark ``family`` (its maps as ``task``), ``solved`` is the share of envs
    whose final world that family calls solved.

    Returns ``{"thinking", "n_envs", "trial_reward": [...], "door_open": [...]}``;
    ``door_open`` is None when the map has no room of angels behind a diggable door; with one,
    ``outcomes`` gives per trial the share of envs that spent the killer on each of
    ``obelisk.research.outcomes.OUTCOMES`` and the zombies left; among the envs whose angels' door was dug,
    when it was, the zombies left and whether the agent stayed at the door
    (``OutcomeRecorder.summary``). Also
    ``trial_reward_se`` (standard errors over the envs) and ``real_minus_first``: the mean and
    standard error over envs of (last-trial reward - first-trial reward), the thinking gain.
    """
    tasks = task if isinstance(task, list) else [task or test_task()]
    replicas = max(1, n_envs // len(tasks))
    real = GridWorldEnv(
        tasks, replicas=replicas, seed=seed, device=device, random_flip=[t.name for t in tasks] == ["test"], **env_cfg
    )
    env = thinking_env(real, thinking, seed, worldmodel, decoy_shift=replicas if len(tasks) > 1 else 0)
    has_door = bool(real.has_angel_door().all())
    recorder = env.recorder = OutcomeRecorder() if has_door else None
    final = run_episode(agent, env, seed, actions, fast)
    returns = final["trial_return"].double()
    gain = returns[:, -1] - returns[:, 0]
    out = {
        "thinking": label(thinking) + ("+mode actions" if actions == "mode" else ""),
        "n_envs": real.batch_size[0],
        "trial_reward": [round(v, 4) for v in final["trial_return"].mean(0).tolist()],
        "door_open": ([round(v, 4) for v in final["trial_door_open"].float().mean(0).tolist()] if has_door else None),
        "trial_reward_se": [round(v, 4) for v in _standard_error(returns).tolist()],
        "real_minus_first": [round(float(gain.mean()), 4), round(float(_standard_error(gain)), 4)],
        "outcomes": recorder.summary() if recorder is not None else None,
        "door_after_imagined": door_after_imagined(final["trial_door_open"]) if has_door else None,
        "door_by_side": (
            door_by_side(final["trial_door_open"], real.flipped()) if has_door and real.random_flip else None
        ),
    }
    if family is not None:
        marks = torch.stack([family.marks(t.rows) for t in tasks]).repeat_interleave(replicas, 0)
        out["solved"] = round(float(family.solved(real.world, marks.to(real.device)).float().mean()), 4)
    return out


def door_by_side(door_open: torch.Tensor, flipped: torch.Tensor) -> dict:
    """P(door open) per trial among the envs that play the map as drawn and among the mirrored
    ones, with the envs counted: an agent that digs one side only shows here.

    >>> opened = torch.tensor([[True, True], [False, True], [False, False]])  # [envs, trials]
    >>> door_by_side(opened, flipped=torch.tensor([False, False, True]))
    {'as_drawn': [[0.5, 1.0], 2], 'mirrored': [[0.0, 0.0], 1]}
    """

    def share(mask):
        n = int(mask.sum())
        return [[round(v, 4) for v in door_open[mask].float().mean(0).tolist()] if n else None, n]

    return {"as_drawn": share(~flipped), "mirrored": share(flipped)}


def door_after_imagined(door_open: torch.Tensor) -> dict | None:
    """Does the real trial repeat what an imagined trial found? P(door open in the last trial)
    among the envs that opened it in some earlier trial, and among those that never did, with
    the envs counted in each: ``{"opened": [p, n], "not_opened": [p, n]}`` (p None where n is 0).

    >>> door_after_imagined(torch.tensor([[True, False, True], [False, False, False], [False, False, True]]))
    {'opened': [1.0, 1], 'not_opened': [0.5, 2]}
    """
    if door_open.shape[1] < 2:
        return None
    imagined, real = door_open[:, :-1].any(1), door_open[:, -1].float()

    def share(mask):
        n = int(mask.sum())
        return [round(float(real[mask].mean()), 4) if n else None, n]

    return {"opened": share(imagined), "not_opened": share(~imagined)}


def _standard_error(x: torch.Tensor) -> torch.Tensor:
    """Standard error of the mean over the first (env) dimension."""
    return x.std(0) / x.shape[0] ** 0.5 if x.shape[0] > 1 else torch.zeros_like(x[0])

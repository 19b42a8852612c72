"""Probes of what in the imagined trials moves the real one: scripted plans, hidden cells, decoys.

Each changes only what the agent imagines, the real trial untouched, and needs simulator
thinking (``ProbesConfig``'s check). ``probed_thinking_env`` builds the ThinkingEnv that
``thinking.probes`` asks for; ``obelisk.episode.thinking_env`` calls it when a probe is on.

* ``plan``: the imagined trials take a scripted plan's actions (``research.planned``), and the
  agent is shown them as its own: the causal test Table 2 approximates, made direct.
* ``hide``: those cells' planes are shown empty while thinking, the imagined world unchanged.
* ``decoy``: env ``i`` imagines env ``i + shift``'s task, a realistic imagination that says
  nothing about the real trial (needs several tasks in the batch: ``eval.pool_file``).

>>> from dataclasses import replace
>>> from obelisk.env import GridWorldEnv
>>> from obelisk.schema import ProbesConfig, ThinkingConfig
>>> from obelisk.tasks import test_task
>>> thinking = ThinkingConfig(mode="simulator", probes=ProbesConfig(hide=["zombie"]))
>>> env = probed_thinking_env(GridWorldEnv([test_task()], replicas=2), thinking, seed=0)
>>> int(env.reset()["observation"][:, env.hidden_planes[0]].sum())  # the zombies are not shown
0
"""

from collections.abc import Sequence

import torch
from tensordict import TensorDictBase

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.research.planned import PlannedSimulator
from obelisk.schema import ThinkingConfig
from obelisk.imagination import imagination_for, imagined_rewards, simulator_kwargs
from obelisk.thinking import ThinkingEnv


class ProbedThinkingEnv(ThinkingEnv):
    """A ThinkingEnv whose imagined trials start from another env's task (``decoy_shift``) and
    hide some cells' planes (``hidden_codes``)."""

    def __init__(self, *args, decoy_shift: int = 0, hidden_codes: Sequence[int] = (), **kwargs):
        self.decoy_shift = int(decoy_shift)
        self.hidden_planes = [slice((code - 1) * C.N_CELLS, code * C.N_CELLS) for code in hidden_codes]
        super().__init__(*args, **kwargs)

    def imagined_start(self) -> TensorDictBase:
        start = super().imagined_start()
        if self.decoy_shift:  # env i imagines env i + shift's task
            start = start.apply(lambda x: x.roll(-self.decoy_shift, dims=0))
        return start

    def shown_while_thinking(self, obs: torch.Tensor) -> torch.Tensor:
        obs = super().shown_while_thinking(obs)
        for plane in self.hidden_planes:
            obs[:, plane] = 0.0
        return obs


def probed_thinking_env(
    real: GridWorldEnv, thinking: ThinkingConfig, seed: int, decoy_shift: int = 0
) -> ProbedThinkingEnv:
    """The simulator-thinking env ``thinking.probes`` describes (``decoy_shift``: the decoy's offset)."""
    probes = thinking.probes
    if probes.decoy and not decoy_shift:
        raise ValueError(
            "thinking.probes.decoy imagines another task of the batch: it needs several tasks (eval.pool_file)"
        )
    if probes.plan is not None:
        imagination = PlannedSimulator(
            real.tasks, probes.plan, **simulator_kwargs(real, seed + 1, imagined_rewards(real, thinking))
        )
    else:
        imagination = imagination_for(real, thinking, seed)
    return ProbedThinkingEnv(
        real,
        imagination,
        thinking.n_thinking_trials,
        thinking.trial_steps,
        blank_imagination=thinking.blank,
        hide_imagined_rewards=thinking.hide_imagined_rewards,
        decoy_shift=decoy_shift if probes.decoy else 0,
        hidden_codes=[C.CODE_OF[name] for name in probes.hide],
        reveal_real_trial=thinking.reveal_real_trial,
    )

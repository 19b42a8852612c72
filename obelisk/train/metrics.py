"""The training-time evaluation, on the benchmark's validation split, as logged under ``<prefix>/``.

Training never looks at a test map: the figures it logs, and the manifest's figures of an
exported agent, come from the validation maps of the benchmark's families (layouts disjoint
from the test split's, ``obelisk.tasks.families.family``). A checkpoint rule may read them.

- ``<prefix>/trial<k>_<figure>``: each trial's reward, P(angel door) and where the killer went,
  on the first family's validation maps (the paper's family by default): Figure 4's curves;
- ``<prefix>/<family>_reward`` and ``<prefix>/<family>_solved``: the real trial on each family's
  validation maps;
- when the agent thinks, the same after blank thinking: ``<prefix>/blank_real_reward`` and
  ``<prefix>/thinking_value`` for the first family, ``<prefix>/<family>_thinking_value`` for each.
"""

import dataclasses
from collections.abc import Sequence

from obelisk.episode import evaluate
from obelisk.schema import ThinkingConfig
from obelisk.tasks.families.suite import FAMILIES, get_family

VALIDATION = "validation"


def evaluation_metrics(
    agent,
    prefix: str,
    env_cfg: dict,
    thinking: ThinkingConfig,
    n_envs: int,
    seed: int,
    device,
    fast: bool = True,
    families: Sequence[str] = tuple(FAMILIES),
    map_seed: int = 0,
) -> dict:
    """The figures above, ``n_envs`` envs per family spread over its validation maps.

    >>> from obelisk.agent.lstm import LSTMActorCritic
    >>> from obelisk.env import GridWorldEnv
    >>> probe = GridWorldEnv([get_family("pen").split(VALIDATION)[0].task])
    >>> agent = LSTMActorCritic(probe.observation_spec, probe.action_spec, hidden_size=8)
    >>> m = evaluation_metrics(agent, "eval", {}, ThinkingConfig(mode="simulator"), 4, 0, "cpu", families=["pen"])
    >>> sorted(k for k in m if not k.startswith("eval/trial"))  # doctest: +NORMALIZE_WHITESPACE
    ['eval/blank_real_reward', 'eval/pen_reward', 'eval/pen_solved', 'eval/pen_thinking_value',
     'eval/thinking_value']
    """
    metrics = {}
    for i, name in enumerate(families):
        family = get_family(name)
        tasks = [m.task for m in family.split(VALIDATION, map_seed)]
        tasks = tasks[:: -(-len(tasks) // n_envs)]  # fewer envs than maps: an even spread of them

        def run(blank: bool) -> dict:
            return evaluate(
                agent,
                env_cfg,
                dataclasses.replace(thinking, blank=blank),
                n_envs,
                seed=seed,
                task=tasks,
                device=device,
                fast=fast,
                family=family,
            )

        result = run(blank=False)
        metrics[f"{prefix}/{name}_reward"] = result["trial_reward"][-1]
        metrics[f"{prefix}/{name}_solved"] = result["solved"]
        if i == 0:
            metrics.update(_per_trial(prefix, result))
        if thinking.thinks:
            blank = run(blank=True)["trial_reward"][-1]
            metrics[f"{prefix}/{name}_thinking_value"] = result["trial_reward"][-1] - blank
            if i == 0:
                metrics[f"{prefix}/blank_real_reward"] = blank
                metrics[f"{prefix}/thinking_value"] = result["trial_reward"][-1] - blank
    return metrics


def _per_trial(prefix: str, result: dict) -> dict:
    """Each trial's reward, P(angel door) and the killer's outcomes of one ``evaluate`` result."""
    metrics = {f"{prefix}/trial{k + 1}_reward": v for k, v in enumerate(result["trial_reward"])}
    metrics.update({f"{prefix}/trial{k + 1}_door_open": v for k, v in enumerate(result["door_open"] or ())})
    for name, shares in (result["outcomes"] or {}).items():  # where the killer went
        metrics.update({f"{prefix}/trial{k + 1}_{name}": v for k, v in enumerate(shares) if v is not None})
    return metrics

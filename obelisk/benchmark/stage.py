"""``python run.py stage=benchmark``: the agent on every family's held-out maps.

For each family in ``benchmark.families``, the ``eval.n_envs`` envs are spread over the maps
of its split (``benchmark.split``: each map gets ``n_envs // n_maps`` envs, at least one) and
play one episode under each condition: simulator thinking, blank thinking (the simulator
with all-zero imagined observations), blind thinking (all-zero imagined rewards too), no
thinking, and the causal test (simulator thinking with the family's key event rewarded 0 and
negative inside the imagination only). Each condition reports the real trial's reward and the
share of envs whose final world the family calls solved, both with standard errors over the
envs. The thinking value is simulator minus the better of blank and none; the strict value,
simulator minus the best of blank, blind and none (blank thinking still shows what its unseeing
actions are paid). Writes ``results.json``, ``results.md`` and ``benchmark.png`` in the run
directory.
"""

import dataclasses
import json
import os
from typing import NamedTuple

import torch
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from obelisk.agent.lstm import LSTMActorCritic
from obelisk.tasks.families.family import Family
from obelisk.tasks.families.maps import BenchmarkMap
from obelisk.tasks.families.suite import check_config, get_family
from obelisk.env import GridWorldEnv
from obelisk.episode import run_episode, thinking_env
from obelisk.schema import ProbesConfig

BLANK, BLIND, NONE = "blank", "blind", "none"
CONTROLS = (BLANK, BLIND, NONE)


class Condition(NamedTuple):
    """One episode a family gets: its imagination, what of it is hidden, its imagined rewards."""

    label: str
    mode: str  # simulator or none
    blank: bool = False  # all-zero imagined observations
    hide_rewards: bool = False  # all-zero imagined rewards
    rewards: dict = {}  # reward events overridden inside the imagination


def conditions(family: Family, true_value: float) -> list[Condition]:
    """Each episode a family gets: simulator, the three controls, then the causal test.

    >>> from obelisk.tasks.families.suite import FAMILIES
    >>> [c.label for c in conditions(FAMILIES["angels"], 2.0)]
    ['simulator', 'blank', 'blind', 'none', 'causal=0.0', 'causal=-4.0']
    """
    causal = [Condition(f"causal={v}", "simulator", rewards={family.key_event: v}) for v in family.causal[1:]]
    return [
        Condition("simulator", "simulator"),
        Condition(BLANK, "simulator", blank=True),
        Condition(BLIND, "simulator", blank=True, hide_rewards=True),
        Condition(NONE, "none"),
        *[c for c in causal if c.rewards[family.key_event] != true_value],
    ]


def summary(reward: torch.Tensor, solved: torch.Tensor) -> dict:
    """Means and standard errors over the envs of the real trial's reward and of ``solved``.

    >>> summary(torch.tensor([1.0, 3.0]), torch.tensor([True, False]))
    {'reward': 2.0, 'reward_se': 1.0, 'solved': 0.5, 'solved_se': 0.3536, 'n_envs': 2}
    """
    n, p = reward.numel(), float(solved.float().mean())
    se = float(reward.std() / n**0.5) if n > 1 else 0.0
    return {
        "reward": round(float(reward.mean()), 4),
        "reward_se": round(se, 4),
        "solved": round(p, 4),
        "solved_se": round((p * (1 - p) / n) ** 0.5, 4),
        "n_envs": n,
    }


def play(
    agent: LSTMActorCritic,
    family: Family,
    maps: list[BenchmarkMap],
    condition: Condition,
    cfg: DictConfig,
    device: str | torch.device,
) -> tuple[dict, torch.Tensor]:
    """One episode of every env of ``maps`` under ``condition``: its summary and ``[B]`` solved."""
    replicas = max(1, int(cfg.eval.n_envs) // len(maps))
    real = GridWorldEnv(
        [m.task for m in maps],
        replicas=replicas,
        seed=int(cfg.seed),
        device=device,
        rewards=dict(cfg.env.rewards),
        dynamics=dict(cfg.env.dynamics),
        max_steps=int(cfg.thinking.trial_steps),
    )
    plain = OmegaConf.to_object(cfg.thinking)
    thinking = dataclasses.replace(
        plain,
        mode=condition.mode,
        blank=condition.blank,
        hide_imagined_rewards=condition.hide_rewards,
        probes=ProbesConfig(),
        rewards={**{k: None for k in plain.rewards}, **condition.rewards},
    )
    env = thinking_env(real, thinking, int(cfg.seed))
    final = run_episode(agent, env, int(cfg.seed), cfg.eval.actions)
    marks = torch.stack([family.marks(m.task.rows) for m in maps]).repeat_interleave(replicas, 0)
    solved = family.solved(real.world, marks.to(device)).cpu()
    return summary(final["trial_return"][:, -1].double().cpu(), solved), solved


def by_group(solved: torch.Tensor, groups: list, replicas: int) -> dict:
    """The solved share per group (a symmetry, a layout) of maps.

    >>> by_group(torch.tensor([True, True, False, True]), ["a", "b"], 2)
    {'a': 1.0, 'b': 0.5}
    """
    per_map = solved.float().view(len(groups), replicas).mean(1)
    out = {}
    for group in dict.fromkeys(groups):
        out[group] = round(float(per_map[[g == group for g in groups]].mean()), 4)
    return out


def run_family(
    agent: LSTMActorCritic, family: Family, cfg: DictConfig, device: str | torch.device, bar: tqdm | None = None
) -> dict:
    """Every condition on ``family``'s split: the family's entry of ``results.json``."""
    from obelisk.tasks.families.maps import SYMMETRY_NAMES

    maps = family.split(cfg.benchmark.split, int(cfg.benchmark.map_seed))
    true_value = float(cfg.env.rewards[family.key_event])
    out = {
        "withheld": list(family.withheld),
        "split": cfg.benchmark.split,
        "n_maps": len(maps),
        "intended": family.intended,
        "description": family.description,
    }
    for condition in conditions(family, true_value):
        out[condition.label], solved = play(agent, family, maps, condition, cfg, device)
        if condition.label == "simulator":
            replicas = solved.numel() // len(maps)
            out["by_symmetry"] = by_group(solved, [SYMMETRY_NAMES[m.symmetry] for m in maps], replicas)
            out["by_layout"] = by_group(solved, [m.layout for m in maps], replicas)
        if bar is not None:
            bar.update(1)
    out.update(value(out, "thinking_value", (BLANK, NONE)))
    out.update(value(out, "strict_value", CONTROLS))
    causal = {str(true_value): out["simulator"]}
    causal.update({label.split("=")[1]: out.pop(label) for label in list(out) if label.startswith("causal=")})
    out["causal"] = {"key_event": family.key_event, **causal}
    return out


def value(out: dict, key: str, controls: tuple[str, ...]) -> dict:
    """Simulator minus the best of ``controls`` by real-trial reward, and its standard error.

    >>> out = {"simulator": {"reward": 1.0, "reward_se": 0.3}, "none": {"reward": 0.5, "reward_se": 0.4}}
    >>> value(out, "thinking_value", ("none",))
    {'thinking_value': 0.5, 'thinking_value_se': 0.5}
    """
    best = max((out[c] for c in controls), key=lambda r: r["reward"])
    se = (out["simulator"]["reward_se"] ** 2 + best["reward_se"] ** 2) ** 0.5
    return {key: round(out["simulator"]["reward"] - best["reward"], 4), f"{key}_se": round(se, 4)}


def compact(results: dict) -> dict:
    """The last JSON line: per family its combination, each condition's reward and solved share,
    the thinking value and the causal test."""
    keep = ("reward", "reward_se", "solved", "solved_se")
    return {
        "benchmark": {
            name: {
                "withheld": r["withheld"],
                **{c: {k: r[c][k] for k in keep} for c in ("simulator", *CONTROLS)},
                **{k: r[k] for k in ("thinking_value", "thinking_value_se", "strict_value", "strict_value_se")},
                "causal": r["causal"],
            }
            for name, r in results.items()
        }
    }


def benchmark_stage(cfg: DictConfig, agent: LSTMActorCritic | None = None, device: str | torch.device = "cpu") -> dict:
    """Run the benchmark, write its files and return ``compact`` of the results."""
    from obelisk.benchmark.report import plot_benchmark, results_markdown
    from obelisk.evaluate import load_models
    from obelisk.checkpoint import manifest
    from obelisk.train.logging import progress_bar

    check_config(cfg)
    agent, _ = load_models(cfg, agent, device=device, need_worldmodel=False)
    families = [get_family(name) for name in cfg.benchmark.families]
    total = sum(len(conditions(f, float(cfg.env.rewards[f.key_event]))) for f in families)
    results = {}
    with progress_bar(total=total, desc="benchmark", unit="episode") as bar:
        for family in families:
            bar.set_postfix_str(family.name)
            results[family.name] = run_family(agent, family, cfg, device, bar)
    meta = manifest(
        cfg,
        n_envs=int(cfg.eval.n_envs),
        agent_checkpoint=cfg.eval.agent_checkpoint,
        benchmark=OmegaConf.to_container(cfg.benchmark, resolve=True),
    )
    with open(os.path.join(cfg.run_dir, "results.json"), "w") as f:
        json.dump({"manifest": meta, "families": results}, f, indent=2)
    with open(os.path.join(cfg.run_dir, "results.md"), "w") as f:
        f.write(results_markdown(results, meta))
    plot_benchmark(results, os.path.join(cfg.run_dir, "benchmark.png"))
    return compact(results)

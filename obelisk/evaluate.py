"""``stage=evaluate``: each trial's true reward and P(angel door broken), per imagination.

The episode itself is ``obelisk.episode.evaluate``; this module loads the models, runs
each mode of ``eval.modes`` and writes the tables and the plot. Imagined trials are
measured by the shadow replay of ``ThinkingEnv`` when the imagination is not the simulator.
"""

import dataclasses
import json
import os
from collections.abc import Callable

from omegaconf import OmegaConf
from tqdm import tqdm

from obelisk.env import GridWorldEnv
from obelisk.episode import evaluate
from obelisk.plots import plot_trials
from obelisk.research.outcomes import OUTCOMES
from obelisk.schema import ProbesConfig, ThinkingConfig
from obelisk.tasks import Task, test_task
from obelisk.tasks.task import load_pool_file, load_task_file


def load_models(cfg, agent=None, worldmodel=None, device="cpu", need_worldmodel: bool | None = None):
    """The agent (default: ``eval.agent_checkpoint``) and, when thinking needs one, the world model."""
    from obelisk.agent import load_agent

    if agent is None:
        probe = GridWorldEnv([test_task()])
        agent, _ = load_agent(cfg.eval.agent_checkpoint, probe.observation_spec, probe.action_spec)
    if need_worldmodel is None:
        need_worldmodel = cfg.thinking.mode in ("worldmodel", "encoded")
    if worldmodel is None and need_worldmodel:
        from obelisk.worldmodel import load_worldmodel

        worldmodel, _ = load_worldmodel(cfg.eval.worldmodel_checkpoint, sizes=dict(cfg.worldmodel.sizes))
    return agent.to(device), (worldmodel.to(device) if worldmodel is not None else None)


def results_table(results: list[dict]) -> str:
    """A markdown table: one row per imagination, trial rewards and P(door open) per trial."""
    n = max(len(r["trial_reward"]) for r in results)
    head = (
        ["thinking"]
        + [f"reward t{k + 1}" for k in range(n)]
        + [f"door t{k + 1}" for k in range(n)]
        + [f"t{n} - t1 (± s.e.)"]
    )
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in results:
        pad = [None] * (n - len(r["trial_reward"]))  # fewer trials (thinking=none): the last is the real one
        doors = pad + (r["door_open"] or [None] * len(r["trial_reward"]))
        cells = (
            [r["thinking"]]
            + ["n/a" if v is None else f"{v:.2f}" for v in pad + r["trial_reward"]]
            + ["n/a" if v is None else f"{v:.3f}" for v in doors]
            + ["{:+.2f} ± {:.2f}".format(*r["real_minus_first"]) if "real_minus_first" in r else "n/a"]
        )
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n" + repeats_table(results) + sides_table(results) + outcomes_table(results)


def sides_table(results: list[dict]) -> str:
    """P(door open) per trial on the map as drawn and on its mirror image (randomly flipped runs)."""
    rows = [r for r in results if r.get("door_by_side")]
    if not rows:
        return ""
    lines = ["", "| thinking | P(door) per trial, map as drawn (envs) | mirrored (envs) |", "|---|---|---|"]
    for r in rows:
        cells = [
            f"{'n/a' if p is None else ' / '.join(f'{v:.3f}' for v in p)} ({n})"
            for p, n in (r["door_by_side"]["as_drawn"], r["door_by_side"]["mirrored"])
        ]
        lines.append("| " + " | ".join([r["thinking"]] + cells) + " |")
    return "\n".join(lines) + "\n"


def repeats_table(results: list[dict]) -> str:
    """P(door in the real trial) after an imagined trial opened it, and after none did."""
    rows = [r for r in results if r.get("door_after_imagined")]
    if not rows:
        return ""
    lines = [
        "",
        "| thinking | P(real door \\| opened while thinking) (envs) | P(real door \\| not) (envs) |",
        "|---|---|---|",
    ]
    for r in rows:
        cells = [
            f"{'n/a' if p is None else f'{p:.3f}'} ({n})"
            for p, n in (r["door_after_imagined"]["opened"], r["door_after_imagined"]["not_opened"])
        ]
        lines.append("| " + " | ".join([r["thinking"]] + cells) + " |")
    return "\n".join(lines) + "\n"


def outcomes_table(results: list[dict]) -> str:
    """Where the killer went, one row per imagination and trial (empty without an angels' door)."""
    rows = [r for r in results if r.get("outcomes")]
    if not rows:
        return ""
    head = (
        ["thinking", "trial"]
        + list(OUTCOMES)
        + ["zombies left", "door dug at step", "zombies left, door dug", "agent at the door, door dug"]
    )
    lines = ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        out = r["outcomes"]
        for k, left in enumerate(out["zombies_left"]):
            shares = [f"{out[name][k]:.3f}" for name in OUTCOMES]
            dug = [
                f"{out[name][k]:.2f}" if out.get(name) and out[name][k] is not None else "-"
                for name in ("door_step", "zombies_left_door_dug", "at_door_door_dug")
            ]
            lines.append("| " + " | ".join([r["thinking"], str(k + 1)] + shares + [f"{left:.2f}"] + dug) + " |")
    return "\n".join(lines) + "\n"


def eval_tasks(cfg) -> Task | list[Task] | None:
    """What ``stage=evaluate`` plays: ``eval.pool_file``'s tasks, ``eval.task_file``'s map, or None
    (the test task)."""
    if cfg.eval.get("pool_file"):
        return load_pool_file(cfg.eval.pool_file)
    return load_task_file(cfg.eval.task_file) if cfg.eval.task_file else None


def _title(cfg) -> str:
    if cfg.eval.get("pool_file"):
        return f"training pool ({cfg.eval.pool_file})"
    return cfg.eval.task_file or "test task"


def mode_thinking(thinking: ThinkingConfig, mode: str) -> ThinkingConfig:
    """The thinking config of one ``eval.modes`` entry: ``thinking.mode`` itself as configured;
    any other imagination plain (no reward overrides, blanking or probes); ``blank`` and
    ``decoy`` are simulator thinking that shows nothing, or another task of the pool; ``blind`` is
    ``blank`` with the imagined rewards shown as 0 too."""
    if mode == thinking.mode:
        return thinking
    plain = dataclasses.replace(
        thinking,
        rewards={k: None for k in thinking.rewards},
        blank=False,
        hide_imagined_rewards=False,
        probes=ProbesConfig(),
    )
    if mode == "blank":
        return dataclasses.replace(plain, mode="simulator", blank=True)
    if mode == "blind":
        return dataclasses.replace(plain, mode="simulator", blank=True, hide_imagined_rewards=True)
    if mode == "decoy":
        return dataclasses.replace(plain, mode="simulator", probes=ProbesConfig(decoy=True))
    return dataclasses.replace(plain, mode=mode)


def results_for_logger(results: list[dict]) -> tuple[dict, list[str], list[list]]:
    """The summary figures (``evaluate/<thinking>/...``) and the per-trial table of ``results``.

    >>> summary, columns, rows = results_for_logger([{"thinking": "simulator", "trial_reward": [1.0, 2.0],
    ...     "door_open": None, "real_minus_first": [1.0, 0.1]}])
    >>> summary["evaluate/simulator/trial2_reward"], columns[:3], rows[1]
    (2.0, ['thinking', 'trial', 'reward'], ['simulator', 2, 2.0, None])
    """
    summary, rows = {}, []
    for r in results:
        name, doors = r["thinking"], r.get("door_open") or [None] * len(r["trial_reward"])
        for k, (reward, door) in enumerate(zip(r["trial_reward"], doors), start=1):
            summary[f"evaluate/{name}/trial{k}_reward"] = reward
            if door is not None:
                summary[f"evaluate/{name}/trial{k}_door_open"] = door
            rows.append([name, k, reward, door])
        summary[f"evaluate/{name}/real_minus_first"] = r["real_minus_first"][0]
    return summary, ["thinking", "trial", "reward", "door_open"], rows


def evaluate_stage(
    cfg, modes, agent=None, worldmodel=None, device="cpu", logger=None, progress: Callable[..., tqdm] = tqdm
) -> dict:
    """Evaluate each imagination in ``modes``, one tick of a ``progress`` bar each; writes
    ``results.json``, ``results.md`` and ``trials.png``, and gives them to ``logger`` (a RunLogger).

    Returns the single result for one mode, else ``{"results": [...]}``.
    """
    needs = any(m in ("worldmodel", "encoded") for m in modes)
    agent, worldmodel = load_models(cfg, agent, worldmodel, device, need_worldmodel=needs)
    task = eval_tasks(cfg)
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    thinking = OmegaConf.to_object(cfg.thinking)
    results = []
    with progress(total=len(modes), desc="evaluate", unit="mode") as bar:
        for mode in modes:
            bar.set_postfix_str(mode)
            results.append(
                evaluate(
                    agent,
                    env_cfg,
                    mode_thinking(thinking, mode),
                    cfg.eval.n_envs,
                    seed=int(cfg.seed),
                    task=task,
                    worldmodel=worldmodel,
                    device=device,
                    actions=cfg.eval.actions,
                )
            )
            bar.update(1)
    out = results[0] if len(results) == 1 else {"results": results}
    with open(os.path.join(cfg.run_dir, "results.json"), "w") as f:
        json.dump(out, f, indent=2)
    with open(os.path.join(cfg.run_dir, "results.md"), "w") as f:
        f.write(results_table(results))
    image = plot_trials(results, os.path.join(cfg.run_dir, "trials.png"), title=_title(cfg))
    if logger is not None:
        logger.log_results(*results_for_logger(results), image=image)
    return out

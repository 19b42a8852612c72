"""Evaluate a trained agent on one map: each trial's true reward and P(angel door broken).

``evaluate`` is the one code path behind training-time evaluation and
``python run.py stage=evaluate``. Imagined trials are measured by the shadow
replay of ``ThinkingEnv`` when the imagination is not the simulator.
"""

import torch
from torchrl.envs.utils import ExplorationType

from obelisk.env import GridWorldEnv
from obelisk.outcomes import OUTCOMES, OutcomeRecorder
from obelisk.tasks import Task, test_task
from obelisk.tasks.task import load_pool_file, load_task_file
from obelisk.thinking import make_thinking_env, worldmodel_options
from obelisk.train.rollout import SUMMARY_KEYS, play_episode


# How the agent picks its actions: ``sample`` from its policy (as in training, the default) or
# take its ``mode``, the most likely action (a diagnostic: how much of a miss is sampling noise).
ACTIONS = {"sample": ExplorationType.RANDOM, "mode": ExplorationType.MODE}


@torch.no_grad()
def run_episode(agent, env, seed: int, actions: str = "sample"):
    """One full episode of every env, the agent's actions picked as ``actions`` says; the final
    step's data."""
    if actions not in ACTIONS:
        raise ValueError(f"eval.actions={actions!r}: must be one of {sorted(ACTIONS)}")
    torch.manual_seed(seed)
    env.set_seed(seed)
    episode = play_episode(agent.wrap_env(env), agent.policy, env.total_steps, keep=SUMMARY_KEYS,
                           exploration=ACTIONS[actions])
    return episode["next"][:, -1]


def evaluate(agent, env_cfg: dict, thinking_cfg: dict, n_envs: int, seed: int,
             task: Task | list[Task] | None = None, worldmodel=None, device="cpu",
             actions: str = "sample") -> dict:
    """Run ``n_envs`` copies of ``task`` (default: the test task, randomly flipped) once.

    ``task`` may be a list (a training pool): ``n_envs // len(task)`` copies of each.

    Returns ``{"thinking", "n_envs", "trial_reward": [...], "door_open": [...]}``;
    ``door_open`` is None when the map has no room of angels behind a diggable door; with one,
    ``outcomes`` gives per trial the share of envs that spent the killer on each of
    ``obelisk.outcomes.OUTCOMES`` and the zombies left; among the envs whose angels' door was dug,
    when it was, the zombies left and whether the agent stayed at the door
    (``OutcomeRecorder.summary``). Also
    ``trial_reward_se`` (standard errors over the envs) and ``real_minus_first``: the mean and
    standard error over envs of (last-trial reward - first-trial reward), the thinking gain.
    """
    tasks = task if isinstance(task, list) else [task or test_task()]
    replicas = max(1, n_envs // len(tasks))
    decoy = thinking_cfg.get("decoy", False)
    if decoy and len(tasks) < 2:
        raise ValueError("decoy thinking imagines another task of the batch: it needs several tasks "
                         "(eval.pool_file)")
    real = GridWorldEnv(tasks, replicas=replicas, seed=seed, device=device,
                        random_flip=[t.name for t in tasks] == ["test"], **env_cfg)
    env = make_thinking_env(real, thinking_cfg["mode"], seed, thinking_cfg["n_thinking_trials"],
                            thinking_cfg["trial_steps"], thinking_cfg.get("rewards") or None,
                            thinking_cfg.get("blank", False), worldmodel,
                            decoy_shift=replicas if decoy else 0, plan=thinking_cfg.get("plan"),
                            hide=thinking_cfg.get("hide") or (),
                            worldmodel_options=worldmodel_options(thinking_cfg))
    has_door = bool(real.has_angel_door().all())
    recorder = env.recorder = OutcomeRecorder() if has_door else None
    final = run_episode(agent, env, seed, actions)
    returns = final["trial_return"].double()
    gain = returns[:, -1] - returns[:, 0]
    return {
        "thinking": thinking_cfg["mode"] + ("+blank" if thinking_cfg.get("blank") else "")
        + ("+decoy" if decoy else "") + (f"+plan:{thinking_cfg['plan']}" if thinking_cfg.get("plan") else "")
        + (f"+hide:{','.join(thinking_cfg['hide'])}" if thinking_cfg.get("hide") else "")
        + ("+mode actions" if actions == "mode" else ""),
        "n_envs": real.batch_size[0],
        "trial_reward": [round(v, 4) for v in final["trial_return"].mean(0).tolist()],
        "door_open": ([round(v, 4) for v in final["trial_door_open"].float().mean(0).tolist()]
                      if has_door else None),
        "trial_reward_se": [round(v, 4) for v in _standard_error(returns).tolist()],
        "real_minus_first": [round(float(gain.mean()), 4), round(float(_standard_error(gain)), 4)],
        "outcomes": recorder.summary() if recorder is not None else None,
        "door_after_imagined": door_after_imagined(final["trial_door_open"]) if has_door else None,
        "door_by_side": (door_by_side(final["trial_door_open"], real.flipped())
                         if has_door and real.random_flip else None),
    }


def door_by_side(door_open: torch.Tensor, flipped: torch.Tensor) -> dict:
    """P(door open) per trial among the envs that play the map as drawn and among the mirrored
    ones, with the envs counted: an agent that digs one side only shows here (session 14).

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
    head = (["thinking"] + [f"reward t{k + 1}" for k in range(n)] + [f"door t{k + 1}" for k in range(n)]
            + [f"t{n} - t1 (± s.e.)"])
    rows = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in results:
        pad = [None] * (n - len(r["trial_reward"]))  # fewer trials (thinking=none): the last is the real one
        doors = pad + (r["door_open"] or [None] * len(r["trial_reward"]))
        cells = [r["thinking"]] + ["n/a" if v is None else f"{v:.2f}" for v in pad + r["trial_reward"]] + \
            ["n/a" if v is None else f"{v:.3f}" for v in doors] + \
            ["{:+.2f} ± {:.2f}".format(*r["real_minus_first"]) if "real_minus_first" in r else "n/a"]
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n" + repeats_table(results) + sides_table(results) + outcomes_table(results)


def sides_table(results: list[dict]) -> str:
    """P(door open) per trial on the map as drawn and on its mirror image (randomly flipped runs)."""
    rows = [r for r in results if r.get("door_by_side")]
    if not rows:
        return ""
    lines = ["", "| thinking | P(door) per trial, map as drawn (envs) | mirrored (envs) |", "|---|---|---|"]
    for r in rows:
        cells = [f"{'n/a' if p is None else ' / '.join(f'{v:.3f}' for v in p)} ({n})"
                 for p, n in (r["door_by_side"]["as_drawn"], r["door_by_side"]["mirrored"])]
        lines.append("| " + " | ".join([r["thinking"]] + cells) + " |")
    return "\n".join(lines) + "\n"


def repeats_table(results: list[dict]) -> str:
    """P(door in the real trial) after an imagined trial opened it, and after none did."""
    rows = [r for r in results if r.get("door_after_imagined")]
    if not rows:
        return ""
    lines = ["", "| thinking | P(real door \\| opened while thinking) (envs) | P(real door \\| not) (envs) |",
             "|---|---|---|"]
    for r in rows:
        cells = [f"{'n/a' if p is None else f'{p:.3f}'} ({n})" for p, n in
                 (r["door_after_imagined"]["opened"], r["door_after_imagined"]["not_opened"])]
        lines.append("| " + " | ".join([r["thinking"]] + cells) + " |")
    return "\n".join(lines) + "\n"


def outcomes_table(results: list[dict]) -> str:
    """Where the killer went, one row per imagination and trial (empty without an angels' door)."""
    rows = [r for r in results if r.get("outcomes")]
    if not rows:
        return ""
    head = ["thinking", "trial"] + list(OUTCOMES) + ["zombies left", "door dug at step", "zombies left, door dug",
                                                     "agent at the door, door dug"]
    lines = ["", "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        out = r["outcomes"]
        for k, left in enumerate(out["zombies_left"]):
            shares = [f"{out[name][k]:.3f}" for name in OUTCOMES]
            dug = [f"{out[name][k]:.2f}" if out.get(name) and out[name][k] is not None else "-"
                   for name in ("door_step", "zombies_left_door_dug", "at_door_door_dug")]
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


def evaluate_stage(cfg, modes, agent=None, worldmodel=None, device="cpu") -> dict:
    """Evaluate each imagination in ``modes``; writes ``results.json``, ``results.md`` and ``trials.png``.

    Returns the single result for one mode, else ``{"results": [...]}``.
    """
    import json
    import os

    from omegaconf import OmegaConf

    from obelisk.plots import plot_trials

    needs = any(m in ("worldmodel", "encoded") for m in modes)
    agent, worldmodel = load_models(cfg, agent, worldmodel, device, need_worldmodel=needs)
    task = eval_tasks(cfg)
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    results = []
    for mode in modes:
        thinking = dict(OmegaConf.to_container(cfg.thinking, resolve=True), mode=mode)
        if mode != cfg.thinking.mode:  # the other imaginations are compared plain
            thinking.update(rewards={}, blank=False, plan=None, hide=[])
        if mode == "blank":  # simulator thinking that shows nothing
            thinking.update(mode="simulator", blank=True)
        if mode == "decoy":  # simulator thinking about another task of the pool
            thinking.update(mode="simulator", decoy=True)
        results.append(evaluate(agent, env_cfg, thinking, cfg.eval.n_envs, seed=int(cfg.seed),
                                task=task, worldmodel=worldmodel, device=device,
                                actions=cfg.eval.get("actions", "sample")))
    out = results[0] if len(results) == 1 else {"results": results}
    with open(os.path.join(cfg.run_dir, "results.json"), "w") as f:
        json.dump(out, f, indent=2)
    with open(os.path.join(cfg.run_dir, "results.md"), "w") as f:
        f.write(results_table(results))
    plot_trials(results, os.path.join(cfg.run_dir, "trials.png"),
                title=_title(cfg))
    return out

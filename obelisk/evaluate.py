"""Evaluate a trained agent on one map: each trial's true reward and P(angel door broken).

``evaluate`` is the one code path behind training-time evaluation and
``python run.py stage=evaluate``. Imagined trials are measured by the shadow
replay of ``ThinkingEnv`` when the imagination is not the simulator.
"""

import torch

from obelisk.env import GridWorldEnv
from obelisk.tasks import Task, test_task
from obelisk.thinking import make_thinking_env
from obelisk.train.rollout import SUMMARY_KEYS, play_episode


@torch.no_grad()
def run_episode(agent, env, seed: int):
    """One full episode of every env with the agent sampling its actions; the final step's data."""
    torch.manual_seed(seed)
    env.set_seed(seed)
    episode = play_episode(agent.wrap_env(env), agent.policy, env.total_steps, keep=SUMMARY_KEYS)
    return episode["next"][:, -1]


def evaluate(agent, env_cfg: dict, thinking_cfg: dict, n_envs: int, seed: int,
             task: Task | None = None, worldmodel=None, device="cpu") -> dict:
    """Run ``n_envs`` copies of ``task`` (default: the test task, randomly flipped) once.

    Returns ``{"thinking", "n_envs", "trial_reward": [...], "door_open": [...]}``;
    ``door_open`` is None when the map has no room of angels behind a diggable door.
    """
    task = task or test_task()
    real = GridWorldEnv([task], replicas=n_envs, seed=seed, device=device,
                        random_flip=task.name == "test", **env_cfg)
    env = make_thinking_env(real, thinking_cfg["mode"], seed, thinking_cfg["n_thinking_trials"],
                            thinking_cfg["trial_steps"], thinking_cfg.get("rewards") or None,
                            thinking_cfg.get("blank", False), worldmodel)
    final = run_episode(agent, env, seed)
    has_door = bool(real.has_angel_door().all())
    return {
        "thinking": thinking_cfg["mode"] + ("+blank" if thinking_cfg.get("blank") else ""),
        "n_envs": n_envs,
        "trial_reward": [round(v, 4) for v in final["trial_return"].mean(0).tolist()],
        "door_open": ([round(v, 4) for v in final["trial_door_open"].float().mean(0).tolist()]
                      if has_door else None),
    }


def load_models(cfg, agent=None, worldmodel=None, device="cpu"):
    """The agent (default: ``eval.agent_checkpoint``) and, when thinking needs one, the world model."""
    from obelisk.agent import load_agent

    if agent is None:
        probe = GridWorldEnv([test_task()])
        agent, _ = load_agent(cfg.eval.agent_checkpoint, probe.observation_spec, probe.action_spec)
    if worldmodel is None and cfg.thinking.mode in ("worldmodel", "encoded"):
        from obelisk.worldmodel import load_worldmodel

        worldmodel, _ = load_worldmodel(cfg.eval.worldmodel_checkpoint)
    return agent.to(device), (worldmodel.to(device) if worldmodel is not None else None)


def evaluate_stage(cfg, agent=None, worldmodel=None, device="cpu") -> dict:
    """``python run.py stage=evaluate``: writes ``results.json`` and ``trials.png`` in the run directory."""
    import json
    import os

    from omegaconf import OmegaConf

    from obelisk.plots import plot_trials

    agent, worldmodel = load_models(cfg, agent, worldmodel, device)
    task = None
    if cfg.eval.task_file:
        with open(cfg.eval.task_file) as f:
            task = Task.from_ascii(f.read(), name=str(cfg.eval.task_file))
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    result = evaluate(agent, env_cfg, OmegaConf.to_container(cfg.thinking), cfg.eval.n_envs,
                      seed=int(cfg.seed), task=task, worldmodel=worldmodel, device=device)
    with open(os.path.join(cfg.run_dir, "results.json"), "w") as f:
        json.dump(result, f, indent=2)
    plot_trials([result], os.path.join(cfg.run_dir, "trials.png"),
                title=f"{task.name if task else 'test task'}: thinking={result['thinking']}")
    return result

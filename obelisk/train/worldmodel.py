"""``stage=train_worldmodel``: E and D first, then P on fresh episodes, as in the paper.

Data: episodes of the trained agent thinking in the simulator, on random
training tasks (never the withheld combination: checked on every batch by
``collect_transitions``). Metrics on held-out training-distribution episodes
and, separately, on the paper family's validation maps (out of distribution; never
a test map, so that nothing about the world model is read off the test split).
"""

import os

import torch

from obelisk.tasks.families.suite import get_family, withheld_combinations
from obelisk.env import GridWorldEnv
from obelisk.tasks import Task
from obelisk.tasks.generate import random_tasks
from obelisk.episode import thinking_env
from obelisk.device import resolve_device
from obelisk.schema import ThinkingConfig
from obelisk.train.logging import progress_bar
from obelisk.worldmodel import (
    TrialData,
    WorldModel,
    collect_transitions,
    evaluate_worldmodel,
    save_worldmodel,
    train_autoencoder,
    train_predictor,
)


def validation_maps(cfg) -> list[Task]:
    """The first benchmark family's validation maps (the paper's family by default)."""
    family = get_family(cfg.benchmark.families[0])
    return [m.task for m in family.split("validation", int(cfg.benchmark.map_seed))]


def agent_episodes(agent, cfg, n_episodes: int, seed: int, maps: list[Task] | None = None, device="cpu"):
    """``n_episodes`` episodes of the agent thinking in the simulator, as whole-trial data.

    Each env batch (``data.batch`` episodes) plays ``data.n_tasks`` fresh random tasks, so the
    data covers ``n_tasks * n_episodes / batch`` distinct tasks (before, every batch replayed
    the same ``n_tasks``: P learnt those 20 maps by heart). ``maps``: these maps instead
    (which may hold a withheld combination: evaluation data only).
    The envs run on ``device`` (the agent's); the data is kept on the CPU.
    """
    data = cfg.worldmodel.data
    tasks_rng = torch.Generator().manual_seed(seed)
    parts = []
    for k, start in enumerate(range(0, n_episodes, data.batch)):
        part = _episode_batch(agent, cfg, min(data.batch, n_episodes - start), seed + 7919 * k, tasks_rng, maps, device)
        part.episode += start
        parts.append(part)
    return TrialData.cat(parts)


def _episode_batch(agent, cfg, n_episodes: int, seed: int, tasks_rng, maps, device):
    th, data = cfg.thinking, cfg.worldmodel.data
    withheld = None if maps else withheld_combinations(cfg.curriculum.withheld)  # and the benchmark's
    tasks = maps or random_tasks(data.n_tasks, tasks_rng, withheld=withheld)
    replicas = max(1, data.batch // len(tasks))
    real = GridWorldEnv(
        tasks,
        replicas,
        seed=seed,
        device=device,
        max_steps=th.trial_steps,
        withheld=withheld,
        rewards=dict(cfg.env.rewards),
        dynamics=dict(cfg.env.dynamics),
    )
    thinking = ThinkingConfig(
        mode="simulator", n_thinking_trials=th.n_thinking_trials, trial_steps=th.trial_steps
    )  # the agent's episodes as it trained
    env = agent.wrap_env(thinking_env(real, thinking, seed))
    torch.manual_seed(seed)
    return collect_transitions(
        env,
        agent.policy,
        n_episodes,
        withheld=withheld,
        episode_steps=env.base_env.total_steps,
        trial_steps=th.trial_steps,
        drop_last_step=True,
        reward_key=("next", "true_reward"),
    )


def _logged(logger, prefix: str, offset: int = 0):
    def log(step: int, metrics: dict) -> None:
        logger.log({f"{prefix}/{k}": v for k, v in metrics.items()}, step=offset + step)
        logger.commit(flush=False)  # at once: only agent training holds its rows until a checkpoint

    return log


def train_worldmodel(cfg, agent, logger, run_dir: str) -> tuple[WorldModel, dict]:
    """Train, evaluate and save (``<run_dir>/worldmodel.pt``) the world model; returns it and metrics.

    The agent, its episodes and the world model run on ``cfg.device``.
    """
    wm, seed, device = cfg.worldmodel, int(cfg.seed), resolve_device(cfg.device)
    agent = agent.to(device)
    torch.manual_seed(seed)
    model = WorldModel(**wm.sizes).to(device)  # initialised on the CPU: the same weights anywhere
    ae, pr, data = wm.autoencoder, wm.predictor, wm.data
    train_autoencoder(
        model,
        agent_episodes(agent, cfg, data.autoencoder_episodes, seed + 11, device=device),
        ae.steps,
        ae.lr,
        ae.batch_size,
        reward_weight=ae.reward_weight,
        seed=seed,
        obs_loss=ae.obs_loss,
        log_every=max(1, ae.steps // 20),
        log=_logged(logger, "worldmodel/ae"),
        progress=progress_bar,
    )
    train_predictor(
        model,
        agent_episodes(agent, cfg, data.predictor_episodes, seed + 12, device=device),
        pr.steps,
        pr.lr,
        pr.batch_size,
        grad_clip=pr.grad_clip,
        seed=seed,
        log_every=max(1, pr.steps // 20),
        log=_logged(logger, "worldmodel/p", ae.steps),
        progress=progress_bar,
    )
    metrics = {}
    for name, maps in (("heldout", None), ("validation", validation_maps(cfg))):
        held = agent_episodes(agent, cfg, data.eval_episodes, seed + 13 + (maps is not None), maps, device=device)
        metrics.update({f"{name}/{k}": v for k, v in evaluate_worldmodel(model, held).items()})
    logger.log({f"worldmodel/{k}": v for k, v in metrics.items()}, step=ae.steps + pr.steps)
    path = os.path.join(run_dir, wm.checkpoint)
    save_worldmodel(path, model, {"metrics": metrics})
    return model, metrics

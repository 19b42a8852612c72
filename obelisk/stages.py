"""The stages behind ``python run.py stage=...``; ``all`` chains them (the main job)."""

import json
import os

from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf

from obelisk.config import make_run_dir, validate
from obelisk.memory import keep_freed_blocks
from obelisk.provenance import code_commit
from obelisk.train.logging import RunLogger, progress_bar
from obelisk.train.resume import prepare


def _group_and_name(run_dir: str) -> tuple[str, str]:
    """Runs of one sweep share a group (the sweep directory); a single run is its own group."""
    try:
        hydra_cfg = HydraConfig.get()
        if hydra_cfg.mode.name == "MULTIRUN":
            return os.path.basename(os.path.normpath(hydra_cfg.sweep.dir)), f"job{hydra_cfg.job.num}"
    except ValueError:  # not under Hydra (tests call stages directly)
        pass
    return os.path.basename(os.path.normpath(run_dir)), "run"


def make_logger(cfg: DictConfig) -> RunLogger:
    group, name = _group_and_name(cfg.run_dir)
    return RunLogger(
        OmegaConf.to_container(cfg.logger),
        cfg.run_dir,
        OmegaConf.to_container(cfg, resolve=True),
        group,
        name,
        resume=cfg.resume,
    )


def _train_agent(cfg: DictConfig, logger: RunLogger):
    from obelisk.checkpoint import manifest
    from obelisk.train.agent import train_agent

    with progress_bar(total=cfg.train.episodes, desc="agent", unit="ep") as bar:
        trainer = train_agent(cfg, cfg.run_dir, logger, progress=bar)
    path = os.path.join(cfg.run_dir, "agent.pt")
    kept = trainer.keep.choose(trainer)  # the checkpoint rule, train.keep
    trainer.export(path, manifest(cfg, episodes=trainer.episode, kept=kept))
    if os.path.isdir(os.path.join(cfg.run_dir, "csv")):  # Figure 4, from the evaluation logs
        from obelisk.plots import plot_training_curve

        plot_training_curve(
            os.path.join(cfg.run_dir, "csv"), os.path.join(cfg.run_dir, "figure4.png"), cfg.curriculum.pretrain_episodes
        )
    return trainer.agent, {"agent": path, "episodes": trainer.episode}


def _train_worldmodel(cfg: DictConfig, logger: RunLogger, agent=None):
    from obelisk.evaluate import load_models
    from obelisk.device import resolve_device
    from obelisk.train.worldmodel import train_worldmodel

    if agent is None:
        agent, _ = load_models(cfg, device=resolve_device(cfg.device), need_worldmodel=False)
    model, metrics = train_worldmodel(cfg, agent, logger, cfg.run_dir)
    return model, {"worldmodel": os.path.join(cfg.run_dir, cfg.worldmodel.checkpoint), **metrics}


def _evaluate(cfg: DictConfig, logger: RunLogger, modes, agent=None, worldmodel=None) -> dict:
    from obelisk.evaluate import evaluate_stage
    from obelisk.device import resolve_device

    return evaluate_stage(
        cfg,
        modes,
        agent=agent,
        worldmodel=worldmodel,
        device=resolve_device(cfg.device),
        logger=logger,
        progress=progress_bar,
    )


def stage_train_agent(cfg: DictConfig, logger: RunLogger) -> dict:
    return _train_agent(cfg, logger)[1]


def stage_train_worldmodel(cfg: DictConfig, logger: RunLogger) -> dict:
    return _train_worldmodel(cfg, logger)[1]


def stage_evaluate(cfg: DictConfig, logger: RunLogger) -> dict:
    return _evaluate(cfg, logger, list(cfg.eval.modes or [cfg.thinking.mode]))


def stage_all(cfg: DictConfig, logger: RunLogger) -> dict:
    """The main job: train the agent, then the world model, then evaluate every imagination."""
    agent, _ = _train_agent(cfg, logger)
    model, _ = _train_worldmodel(cfg, logger, agent)
    modes = [cfg.thinking.mode] + [m for m in ("simulator", "encoded", "worldmodel") if m != cfg.thinking.mode]
    return _evaluate(cfg, logger, modes, agent, model)


def stage_watch(cfg: DictConfig, logger: RunLogger) -> dict:
    from obelisk.evaluate import load_models
    from obelisk.tasks import test_task
    from obelisk.tasks.task import load_task_file
    from obelisk.device import resolve_device
    from obelisk.watch import watch

    device = resolve_device("cpu")  # one env: the CPU is fastest
    agent, worldmodel = load_models(cfg, device=device)
    task = load_task_file(cfg.eval.task_file) if cfg.eval.task_file else test_task()
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    result = watch(
        agent, env_cfg, OmegaConf.to_object(cfg.thinking), task, int(cfg.seed), cfg.run_dir, worldmodel=worldmodel
    )
    logger.log_gif("watch", result["gif"])
    return result


def stage_benchmark(cfg: DictConfig, logger: RunLogger) -> dict:
    from obelisk.benchmark.stage import benchmark_stage
    from obelisk.train.agent import resolve_device

    return benchmark_stage(cfg, device=resolve_device(cfg.device))


HANDLERS = {
    "train_agent": stage_train_agent,
    "train_worldmodel": stage_train_worldmodel,
    "evaluate": stage_evaluate,
    "watch": stage_watch,
    "all": stage_all,
    "benchmark": stage_benchmark,
}


def run_stage(cfg: DictConfig) -> dict:
    code_commit()  # now: the manifests written at the end name the code that ran
    validate(cfg)  # before anything is written
    make_run_dir(cfg.run_dir)
    prepare(cfg)  # a resume without a checkpoint, or with other settings, stops here
    import torch  # here: a bad input fails before torch and TorchRL load

    torch.set_num_threads(max(1, min(torch.get_num_threads(), os.cpu_count() or 1)))
    keep_freed_blocks()  # fresh batch-sized tensors each step reuse warm pages (obelisk.memory)
    logger = make_logger(cfg)
    try:
        if cfg.stage not in HANDLERS:
            raise NotImplementedError(f"stage={cfg.stage} is not built yet")
        result = HANDLERS[cfg.stage](cfg, logger)
    except BaseException:
        logger.close(failed=True)
        raise
    logger.close()
    print(json.dumps(result))
    return result

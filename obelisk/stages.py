"""The stages behind ``python run.py stage=...``; ``all`` chains them (the main job)."""

import json
import os
import subprocess
import sys

import torch
from hydra.core.hydra_config import HydraConfig
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from obelisk.config import validate
from obelisk.train.logging import RunLogger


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
    return RunLogger(OmegaConf.to_container(cfg.logger), cfg.run_dir,
                     OmegaConf.to_container(cfg, resolve=True), group, name)


def manifest(cfg: DictConfig, **extra) -> dict:
    """What produced an artefact: the command, seed, git commit and the given metrics."""
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True,
                                cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    except OSError:
        commit = ""
    return {"command": "python run.py " + " ".join(sys.argv[1:]), "seed": int(cfg.seed),
            "git_commit": commit, **extra}


def stage_train_agent(cfg: DictConfig, logger: RunLogger) -> dict:
    from obelisk.agent import save_agent
    from obelisk.train.agent import train_agent

    with tqdm(total=cfg.train.episodes, desc="agent", unit="ep", dynamic_ncols=True,
              mininterval=1 if sys.stderr.isatty() else 30) as bar:
        trainer = train_agent(cfg, cfg.run_dir, logger, progress=bar)
    path = os.path.join(cfg.run_dir, "agent.pt")
    save_agent(path, trainer.agent, manifest(cfg, episodes=trainer.episode, **trainer.last_eval))
    return {"agent": path, "episodes": trainer.episode}


def stage_evaluate(cfg: DictConfig, logger: RunLogger) -> dict:
    from obelisk.evaluate import evaluate_stage
    from obelisk.train.agent import resolve_device

    return evaluate_stage(cfg, device=resolve_device(cfg.device))


def run_stage(cfg: DictConfig) -> dict:
    validate(cfg)  # before anything is written
    torch.set_num_threads(max(1, min(torch.get_num_threads(), os.cpu_count() or 1)))
    os.makedirs(cfg.run_dir, exist_ok=True)
    logger = make_logger(cfg)
    try:
        handlers = {"train_agent": stage_train_agent, "evaluate": stage_evaluate}
        if cfg.stage not in handlers:
            raise NotImplementedError(f"stage={cfg.stage} is not built yet")
        result = handlers[cfg.stage](cfg, logger)
    finally:
        logger.close()
    print(json.dumps(result))
    return result

"""Config schemas and checks: a typo or a bad value fails at start, in one line naming the key.

``conf/config.yaml`` puts ``obelisk_schema`` (``ObeliskConfig`` below) first in its
defaults list, so Hydra merges every yaml and every override into these dataclasses:
a wrong type or an unknown key fails at composition. The values live in the yaml
files (``MISSING`` here means "the yaml gives it"); this file gives only types.
``validate`` adds the checks types cannot express (ranges, choices), and ``cli``
turns the expected errors into ``error: <message>`` and exit status 2.

The ``worldmodel`` group is typed ``Any`` (not validated yet).
"""

import functools
import os
import re
import sys
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, List, Optional

from hydra.core.config_store import ConfigStore
from hydra.core.hydra_config import HydraConfig
from hydra.errors import HydraException
from omegaconf import MISSING, DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

STAGES = ("train_agent", "train_worldmodel", "evaluate", "watch", "all")
THINKING_MODES = ("simulator", "worldmodel", "encoded", "none")
EVAL_MODES = THINKING_MODES + ("blank",)  # blank: simulator thinking with all-zero observations
TRAIN_THINKING_MODES = ("simulator", "none")  # training never thinks in a learned model
ADVANTAGES = ("gae", "mc")
GRADIENTS = ("rollout", "recompute")  # how the loss gets the LSTM's graph (conf/agent/lstm.yaml)
WANDB_MODES = ("offline", "online")


@dataclass
class RewardsConfig:
    zombie_killed: float = MISSING
    zombie_killed_by_angel: float = MISSING
    cow_killed: float = MISSING
    fruit: float = MISSING
    zombie_touch: float = MISSING


@dataclass
class DynamicsConfig:
    zombie_chase_p: float = MISSING
    regrow_steps: int = MISSING


@dataclass
class EnvConfig:
    rewards: RewardsConfig = field(default_factory=RewardsConfig)
    dynamics: DynamicsConfig = field(default_factory=DynamicsConfig)


@dataclass
class NetConfig:
    _target_: str = MISSING
    hidden_size: int = MISSING


@dataclass
class LossConfig:
    entropy_coeff: float = MISSING
    critic_coeff: float = MISSING
    advantage: str = MISSING
    gamma: float = MISSING
    lmbda: float = MISSING
    max_grad_norm: float = MISSING
    reward_scale: float = MISSING
    advantage_norm: bool = MISSING
    gradient: str = MISSING


@dataclass
class OptimConfig:
    # A new optimiser argument (weight_decay, betas...) needs a field here first.
    _target_: str = MISSING
    _partial_: bool = True
    lr: float = MISSING


@dataclass
class AgentConfig:
    net: NetConfig = field(default_factory=NetConfig)
    loss: LossConfig = field(default_factory=LossConfig)
    optim: OptimConfig = field(default_factory=OptimConfig)


@dataclass
class CurriculumConfig:
    _target_: str = MISSING
    n_tasks: int = MISSING
    replicas: int = MISSING
    pretrain_episodes: int = MISSING
    generate_every: int = MISSING
    replace_fraction: float = MISSING
    withheld: List[str] = MISSING
    baseline: str = MISSING


@dataclass
class ThinkingConfig:
    mode: str = MISSING
    train_mode: str = MISSING
    n_thinking_trials: int = MISSING
    trial_steps: int = MISSING
    rewards: Dict[str, Optional[float]] = field(default_factory=dict)  # None: as in env
    blank: bool = False


@dataclass
class LoggerConfig:
    backend: str = MISSING
    csv: bool = MISSING
    mode: str = "offline"     # wandb only
    project: str = "obelisk"  # wandb only


@dataclass
class TrainConfig:
    episodes: int = MISSING
    eval_every: int = MISSING
    eval_envs: int = MISSING
    checkpoint_every: int = MISSING
    log_every: int = MISSING


@dataclass
class EvalConfig:
    n_envs: int = MISSING
    modes: Optional[List[str]] = None  # imaginations to compare; None: [thinking.mode]
    task_file: Optional[str] = None
    pool_file: Optional[str] = None  # a training run's curriculum.json: evaluate on its tasks
    agent_checkpoint: str = MISSING
    worldmodel_checkpoint: str = MISSING


@dataclass
class ObeliskConfig:
    env: EnvConfig = field(default_factory=EnvConfig)
    agent: AgentConfig = field(default_factory=AgentConfig)
    worldmodel: Any = MISSING  # conf/worldmodel: not validated yet
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    thinking: ThinkingConfig = field(default_factory=ThinkingConfig)
    logger: LoggerConfig = field(default_factory=LoggerConfig)
    stage: str = MISSING
    seed: int = MISSING
    device: str = MISSING
    resume: bool = MISSING
    run_dir: str = MISSING
    train: TrainConfig = field(default_factory=TrainConfig)
    eval: EvalConfig = field(default_factory=EvalConfig)


ConfigStore.instance().store(name="obelisk_schema", node=ObeliskConfig)


# -- value checks that types cannot express --------------------------------------
AT_LEAST_ONE = ("curriculum.n_tasks", "curriculum.replicas", "curriculum.generate_every",
                "train.episodes", "train.eval_every", "train.eval_envs", "train.checkpoint_every",
                "train.log_every", "eval.n_envs", "agent.net.hidden_size", "thinking.trial_steps")
AT_LEAST_ZERO = ("curriculum.pretrain_episodes", "thinking.n_thinking_trials",
                 "agent.loss.entropy_coeff", "agent.loss.critic_coeff")
ABOVE_ZERO = ("agent.optim.lr", "agent.loss.max_grad_norm")
RANGES = {"env.dynamics.zombie_chase_p": (0, 1), "curriculum.replace_fraction": (0, 1),
          "agent.loss.gamma": (0, 1), "agent.loss.lmbda": (0, 1),
          "env.dynamics.regrow_steps": (0, 255)}  # the regrowth timers are uint8


def _choices() -> dict:
    from obelisk.curriculum import BASELINES
    from obelisk.train.logging import BACKENDS  # torchrl: imported only when a run starts

    return {"stage": STAGES, "thinking.mode": THINKING_MODES,
            "thinking.train_mode": TRAIN_THINKING_MODES, "agent.loss.advantage": ADVANTAGES,
            "agent.loss.gradient": GRADIENTS, "curriculum.baseline": BASELINES,
            "logger.backend": BACKENDS, "logger.mode": WANDB_MODES}


def _check_names(cfg: DictConfig) -> None:
    from obelisk.env.cells import NAMES

    for name in cfg.curriculum.withheld:
        if name not in NAMES.values():
            raise ValueError(f"curriculum.withheld holds {name!r}, not an element; "
                             f"choose from {', '.join(sorted(NAMES.values()))}")
    for name in cfg.thinking.rewards:
        if name not in cfg.env.rewards:
            raise ValueError(f"thinking.rewards.{name} is not a reward; "
                             f"choose from {', '.join(cfg.env.rewards)}")


def _check_device(name: str) -> None:
    import torch

    if name != "auto":
        try:
            torch.device(name)
        except RuntimeError:
            raise ValueError(f"device={name!r} is unknown; use auto, cpu, cuda or cuda:N") from None


def validate(cfg: DictConfig) -> None:
    """Raise a one-line ValueError naming the first bad key of a composed config."""
    for key, choices in _choices().items():
        value = OmegaConf.select(cfg, key)
        if value not in choices:
            raise ValueError(f"{key}={value!r} is unknown; choose one of {', '.join(choices)}")
    for keys, bound, ok in ((AT_LEAST_ONE, ">= 1", lambda v: v >= 1),
                            (AT_LEAST_ZERO, ">= 0", lambda v: v >= 0),
                            (ABOVE_ZERO, "> 0", lambda v: v > 0)):
        for key in keys:
            if not ok(OmegaConf.select(cfg, key)):
                raise ValueError(f"{key}={OmegaConf.select(cfg, key)} must be {bound}")
    for key, (low, high) in RANGES.items():
        if not low <= OmegaConf.select(cfg, key) <= high:
            raise ValueError(f"{key}={OmegaConf.select(cfg, key)} must be in [{low}, {high}]")
    for mode in cfg.eval.modes or ():
        if mode not in EVAL_MODES:
            raise ValueError(f"eval.modes holds {mode!r}; choose from {', '.join(EVAL_MODES)}")
    _check_names(cfg)
    _check_device(cfg.device)
    if cfg.eval.task_file is not None:
        from obelisk.tasks.task import load_task_file

        load_task_file(cfg.eval.task_file)  # a bad map fails now, not after training
    if cfg.eval.pool_file is not None:
        from obelisk.tasks.task import load_pool_file

        if cfg.eval.task_file is not None:
            raise ValueError("eval.task_file and eval.pool_file are both set; choose one")
        load_pool_file(cfg.eval.pool_file)


# -- the command line: expected errors in one line -----------------------------------
EXPECTED_ERRORS = (ValueError, FloatingPointError, HydraException, OmegaConfBaseException)


def _omegaconf_line(err: OmegaConfBaseException) -> str:
    head = (str(err).splitlines() or [type(err).__name__])[0].strip()
    key = getattr(err, "full_key", None)
    return f"{head} (key {key})" if key and key not in head else head


def one_line(err: BaseException) -> str:
    """The message of ``err`` in one line; Hydra's lists of options become comma-separated."""
    if isinstance(err, OmegaConfBaseException):
        return _omegaconf_line(err)
    text = str(err).split("\nConfig search path:")[0]
    text = re.sub(r"\n\t", ", ", re.sub(r":\n\t", ": ", text))
    lines = [line.strip() for line in text.splitlines() if line.strip()] or [type(err).__name__]
    if isinstance(err.__cause__, OmegaConfBaseException):  # Hydra wraps what OmegaConf found
        lines[0] = f"{lines[0].rstrip('.')}: {_omegaconf_line(err.__cause__)}"
    return "; ".join(lines)


_REPORT = {"one_line": False}  # set by cli: print expected errors in one line


def one_line_errors(task: Callable[[DictConfig], Any]) -> Callable[[DictConfig], Any]:
    """Decorate the Hydra task function: under ``cli``, an expected error of a single run
    prints one line and exits 2 here, before Hydra adds its own report line. A sweep's
    jobs raise as usual, so that Hydra still runs the other jobs and names the failed one."""

    @functools.wraps(task)
    def wrapped(cfg: DictConfig) -> Any:
        try:
            return task(cfg)
        except EXPECTED_ERRORS as err:
            if not _REPORT["one_line"] or HydraConfig.get().mode.name == "MULTIRUN":
                raise
            _exit_with(err)

    return wrapped


def _exit_with(err: BaseException) -> None:
    print(f"error: {one_line(err)}", file=sys.stderr)
    sys.exit(2)


def cli(main: Callable[[], Any]) -> None:
    """Run a ``@hydra.main`` function; an expected error prints ``error: <message>`` and exits 2.

    ``HYDRA_FULL_ERROR=1`` keeps the full traceback.
    """
    _REPORT["one_line"] = os.environ.get("HYDRA_FULL_ERROR") != "1"
    os.environ["HYDRA_FULL_ERROR"] = "1"  # so that Hydra raises to us instead of printing its report
    try:
        main()
    except EXPECTED_ERRORS as err:
        if not _REPORT["one_line"]:
            raise
        _exit_with(err)

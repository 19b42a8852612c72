"""Config checks: a typo or a bad value fails at start, in one line naming the key.

Types and keys are checked as Hydra composes, against the schema of ``obelisk/schema.py``
(imported here, which registers it). ``validate`` adds the checks types cannot express
(ranges, choices, files), and ``cli`` turns the expected errors into ``error: <message>``
and exit status 2.
"""

import functools
import math
import os
import re
import struct
import sys
from typing import Any, Callable, Iterator

from hydra.core.hydra_config import HydraConfig
from hydra.errors import HydraException
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

import obelisk.schema  # noqa: F401  registers obelisk_schema, which conf/config.yaml names
from obelisk.choices import (
    ACTIONS,
    ADVANTAGES,
    BASELINES,
    CELL_NAMES,
    DECODER_KERNELS,
    EVAL_MODES,
    GRADIENTS,
    KEEP_RULES,
    LOGGERS,
    OBS_LOSSES,
    STAGES,
    TRAIN_THINKING_MODES,
    WANDB_MODES,
)

# -- value checks that types cannot express --------------------------------------
AT_LEAST_ONE = (
    "curriculum.n_tasks",
    "curriculum.replicas",
    "curriculum.generate_every",
    "train.episodes",
    "train.eval_every",
    "train.eval_envs",
    "train.checkpoint_every",
    "train.log_every",
    "eval.n_envs",
    "agent.net.hidden_size",
    *(
        f"worldmodel.{k}"
        for k in (
            "sizes.hidden_autoencoder",
            "sizes.hidden_predictor",
            "sizes.latent_bits",
            "autoencoder.steps",
            "autoencoder.batch_size",
            "predictor.steps",
            "predictor.batch_size",
            "data.n_tasks",
            "data.batch",
            "data.autoencoder_episodes",
            "data.predictor_episodes",
            "data.eval_episodes",
        )
    ),
)
AT_LEAST_ZERO = (
    "curriculum.pretrain_episodes",
    "curriculum.keep_starting",
    "curriculum.warmup_episodes",
    "agent.loss.entropy_coeff",
    "agent.loss.critic_coeff",
    "worldmodel.autoencoder.reward_weight",
    "agent.loss.imagined_reward_coeff",
    "agent.loss.imagined_entropy_scale",
)
ABOVE_ZERO = (
    "agent.optim.lr",
    "agent.loss.max_grad_norm",
    "worldmodel.autoencoder.lr",
    "worldmodel.predictor.lr",
    "worldmodel.predictor.grad_clip",
)
RANGES = {
    "env.dynamics.zombie_chase_p": (0, 1),
    "curriculum.replace_fraction": (0, 1),
    "agent.loss.gamma": (0, 1),
    "agent.loss.lmbda": (0, 1),
    "worldmodel.sizes.latent_bits": (1, 16),  # P's softmax has 2**latent_bits logits
    "agent.net.egocentric_radius": (0, 8),  # 0: flat input; 8 sees the whole 9x9 world
    "env.dynamics.regrow_steps": (0, 255),
}  # the regrowth timers are uint8


def _choices() -> dict:
    return {
        "stage": STAGES,
        "agent.loss.advantage": ADVANTAGES,
        "agent.loss.gradient": GRADIENTS,
        "curriculum.baseline": BASELINES,
        "logger.backend": LOGGERS,
        "logger.mode": WANDB_MODES,
        "curriculum.warmup_thinking": (None, *TRAIN_THINKING_MODES),
        "eval.actions": ACTIONS,
        "train.keep": KEEP_RULES,
        "worldmodel.sizes.decoder_kernel": DECODER_KERNELS,
        "worldmodel.autoencoder.obs_loss": OBS_LOSSES,
    }


def _check_names(cfg: DictConfig) -> None:
    for name in cfg.curriculum.withheld:
        if name not in CELL_NAMES:
            raise ValueError(
                f"curriculum.withheld holds {name!r}, not an element; choose from {', '.join(sorted(CELL_NAMES))}"
            )
    # Imported here, as below: a config that needs no map or checkpoint is checked without torch.
    if cfg.curriculum.starting_tasks is not None or cfg.curriculum.warmup_tasks is not None:
        from obelisk.tasks.library import starting_tasks
    if cfg.curriculum.starting_tasks is not None:
        starting_tasks(cfg.curriculum.starting_tasks)  # an unknown name fails now, one line
    if cfg.curriculum.warmup_tasks is not None:
        try:
            starting_tasks(cfg.curriculum.warmup_tasks)
        except ValueError as err:
            raise ValueError(str(err).replace("starting_tasks", "warmup_tasks", 1)) from None
    for name in cfg.thinking.rewards:
        if name not in cfg.env.rewards:
            raise ValueError(f"thinking.rewards.{name} is not a reward; choose from {', '.join(cfg.env.rewards)}")


def _check_device(name: str) -> None:
    if name in ("auto", "cpu"):  # here, not at the top: checking these needs no torch
        return
    from obelisk.device import check_device

    check_device(name)


def _floats(node: Any, prefix: str = "") -> Iterator[tuple[str, float]]:
    """Every float value of a config, with its dotted key."""
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _floats(value, f"{prefix}{key}.")
    elif isinstance(node, list):
        for k, value in enumerate(node):
            yield from _floats(value, f"{prefix[:-1]}[{k}].")
    elif isinstance(node, float):
        yield prefix[:-1], node


def _finite32(value: float) -> bool:
    return math.isfinite(value) and math.isfinite(struct.unpack("f", struct.pack("f", value))[0])


ADAM_FIRST_STEP = 1 / (1 - 0.9)  # Adam's first step scales the lr by 1 / (1 - beta1), in float32


def _check_floats(cfg: DictConfig) -> None:
    """Refuse a float that float32, the tensors' type, cannot hold (1e39 is inf there; nan is never a setting),
    and a learning rate whose first Adam step it cannot hold."""
    for key, value in _floats(OmegaConf.to_container(cfg, resolve=False)):
        if not _finite32(value):
            raise ValueError(f"{key}={value} is not a finite float32 (largest: 3.4e38)")
        if key.endswith(".lr") and not _finite32(value * ADAM_FIRST_STEP):
            raise ValueError(
                f"{key}={value} is too large: Adam's first step, lr / (1 - beta1) = "
                f"{value * ADAM_FIRST_STEP:.3g}, is not a finite float32"
            )


def make_run_dir(path: str) -> None:
    """Create the run directory and write a probe file in it, or fail in one line naming it."""
    import tempfile

    try:
        os.makedirs(path, exist_ok=True)
    except OSError as err:
        raise ValueError(f"run_dir={path!r} cannot be created ({err.strerror or err})") from None
    try:
        with tempfile.TemporaryFile(dir=path):
            pass
    except OSError as err:  # os.access says yes to root even where nothing can be written
        raise ValueError(f"run_dir={path!r} is not writable ({err.strerror or err})") from None


def _needs_worldmodel(cfg: DictConfig) -> bool:
    if cfg.stage == "evaluate":
        return any(m in ("worldmodel", "encoded") for m in (cfg.eval.modes or [cfg.thinking.mode]))
    return cfg.stage == "watch" and cfg.thinking.mode in ("worldmodel", "encoded")


def _check_files(cfg: DictConfig) -> None:
    """The checkpoints this stage will read open as weights (never as code), named by their key."""
    keys = []
    if cfg.stage in ("evaluate", "watch", "train_worldmodel", "benchmark"):
        keys.append("eval.agent_checkpoint")
    if _needs_worldmodel(cfg):
        keys.append("eval.worldmodel_checkpoint")
    if cfg.stage in ("train_agent", "all") and cfg.train.init_agent:
        keys.append("train.init_agent")
    if not keys:
        return
    from obelisk.checkpoint import safe_load

    for key in keys:
        try:
            safe_load(OmegaConf.select(cfg, key))
        except ValueError as err:
            raise ValueError(f"{key}: {err}") from None


def validate(cfg: DictConfig) -> None:
    """Raise a one-line ValueError naming the first bad key of a composed config."""
    for key, choices in _choices().items():
        value = OmegaConf.select(cfg, key)
        if value not in choices:
            raise ValueError(f"{key}={value!r} is unknown; choose one of {', '.join(map(str, choices))}")
    _check_floats(cfg)
    for keys, bound, ok in (
        (AT_LEAST_ONE, ">= 1", lambda v: v >= 1),
        (AT_LEAST_ZERO, ">= 0", lambda v: v >= 0),
        (ABOVE_ZERO, "> 0", lambda v: v > 0),
    ):
        for key in keys:
            if not ok(OmegaConf.select(cfg, key)):
                raise ValueError(f"{key}={OmegaConf.select(cfg, key)} must be {bound}")
    for key, (low, high) in RANGES.items():
        if not low <= OmegaConf.select(cfg, key) <= high:
            raise ValueError(f"{key}={OmegaConf.select(cfg, key)} must be in [{low}, {high}]")
    for mode in cfg.eval.modes or ():
        if mode not in EVAL_MODES:
            raise ValueError(f"eval.modes holds {mode!r}; choose from {', '.join(EVAL_MODES)}")
    OmegaConf.to_object(cfg.thinking)  # ThinkingConfig checks its own options (obelisk.schema)
    _check_names(cfg)
    _check_device(cfg.device)
    if cfg.stage == "benchmark" and cfg.get("benchmark") is not None:  # only it reads the group, whose
        from obelisk.tasks.families.suite import check_config  # check loads TorchRL

        check_config(cfg)
    if cfg.eval.task_file is not None:
        from obelisk.tasks.task import load_task_file

        load_task_file(cfg.eval.task_file)  # a bad map fails now, not after training
    if cfg.eval.pool_file is not None:
        if cfg.eval.task_file is not None:
            raise ValueError("eval.task_file and eval.pool_file are both set; choose one")
        from obelisk.tasks.task import load_pool_file

        load_pool_file(cfg.eval.pool_file)
    if "decoy" in (cfg.eval.modes or ()) and cfg.eval.pool_file is None:
        raise ValueError("eval.modes holds 'decoy', which imagines another task of a pool; set eval.pool_file")
    _check_files(cfg)


# -- the command line: expected errors in one line -----------------------------------
# OSError: a directory or file that cannot be made or read (``hydra.run.dir=/proc/x``, a full disk).
EXPECTED_ERRORS = (ValueError, FloatingPointError, HydraException, OmegaConfBaseException, OSError)


def _omegaconf_line(err: OmegaConfBaseException) -> str:
    head = (str(err).splitlines() or [type(err).__name__])[0].strip()
    key = getattr(err, "full_key", None)
    return f"{head} (key {key})" if key and key not in head else head


def one_line(err: BaseException) -> str:
    """The message of ``err`` in one line; Hydra's lists of options become comma-separated."""
    if isinstance(err, OmegaConfBaseException):
        return _omegaconf_line(err)
    if isinstance(err, OSError) and err.filename is not None:
        return f"{err.filename}: {err.strerror or type(err).__name__}"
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

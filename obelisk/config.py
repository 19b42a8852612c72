"""Config checks: a typo or a bad value fails at start, in one line naming the key.

Types and keys are checked as Hydra composes, against the schema of ``obelisk/schema.py``
(imported here, which registers it). ``validate`` adds the checks types cannot express
(ranges, choices, files); ``obelisk.errors`` turns the expected errors into ``error: <message>``
and exit status 2.
"""

import math
import os
import struct
from typing import Any, Iterator

from omegaconf import DictConfig, OmegaConf

import obelisk.schema  # noqa: F401  registers obelisk_schema, which conf/config.yaml names
from obelisk.choices import (
    ACTIONS,
    ADVANTAGES,
    BASELINES,
    FRESH_KINDS,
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
    "curriculum.fresh_tasks",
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
BELOW_ZERO = ("curriculum.room_curse_scale",)  # a cursed kill costs
RANGES = {
    "env.dynamics.zombie_chase_p": (0, 1),
    "curriculum.replace_fraction": (0, 1),
    "curriculum.fresh_rooms": (0, 1),
    "curriculum.room_poison": (0, 1),
    "curriculum.room_curse": (0, 1),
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
        "curriculum.fresh_kind": FRESH_KINDS,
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
        (BELOW_ZERO, "< 0", lambda v: v < 0),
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

"""Resuming agent training, and refusing surprises.

``resume=true`` needs the run directory's ``agent_training.pt``. Each such checkpoint records the
settings of the run that wrote it; a resume whose settings differ (outside ``FREE``) lists every
difference in one line and stops, unless ``resume_accept_changes=true``. Every resume is recorded
in ``<run_dir>/resumes.json``, with the old and the new value of each changed key; the first run's
settings stay in ``<run_dir>/config_first.yaml``, which no resume writes (Hydra rewrites
``.hydra/config.yaml`` at every start). A resumed optimiser takes ``agent.optim.lr`` from the new
settings (``AgentTrainer.load``); a change of optimiser kind is refused.
"""

import json
import os
from typing import Any, Iterator

from omegaconf import DictConfig, OmegaConf

CHECKPOINT = "agent_training.pt"
TRAINING_STAGES = ("train_agent", "all")
# Keys free to differ: where training stops, which stage runs, where and how it logs, what is evaluated.
FREE = ("resume", "resume_accept_changes", "stage", "run_dir", "train.episodes", "logger", "eval")
ABSENT = "(absent)"


def settings(cfg: DictConfig) -> dict:
    """The run's settings as plain containers (interpolations resolved where they can be)."""
    try:
        return OmegaConf.to_container(cfg, resolve=True)
    except Exception:  # an interpolation that only Hydra resolves (a config composed in a test)
        return OmegaConf.to_container(cfg, resolve=False)


def _flat(node: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:
    if isinstance(node, dict) and node:
        for key, value in node.items():
            yield from _flat(value, f"{prefix}{key}.")
    else:
        yield prefix[:-1], node


def schema_defaults() -> dict:
    """Every typed key's default (``obelisk.schema.ObeliskConfig``), as dotted keys."""
    from obelisk.schema import ObeliskConfig

    return dict(_flat(OmegaConf.to_container(OmegaConf.structured(ObeliskConfig))))


def differences(old: dict, new: dict, defaults: dict | None = None) -> dict[str, tuple]:
    """``{key: (old value, new value)}`` for every dotted key that differs, outside ``FREE``.

    A key the old settings lack and the new hold at its default in ``defaults`` is no difference:
    the option came after the checkpoint, and its default is how the code behaved before it.

    >>> differences({"seed": 0, "train": {"episodes": 4, "log_every": 1}},
    ...             {"seed": 1, "train": {"episodes": 8, "log_every": 1}, "extra": True})
    {'extra': ('(absent)', True), 'seed': (0, 1)}
    >>> differences({"seed": 0}, {"seed": 0, "extra": True}, defaults={"extra": True})
    {}
    """
    before, after, defaults = dict(_flat(old)), dict(_flat(new)), defaults or {}
    added_at_default = {key for key in after.keys() - before.keys() if key in defaults and defaults[key] == after[key]}
    return {
        key: (before.get(key, ABSENT), after.get(key, ABSENT))
        for key in sorted(before.keys() | after.keys())
        if not any(key == f or key.startswith(f + ".") for f in FREE)
        and before.get(key, ABSENT) != after.get(key, ABSENT)
        and key not in added_at_default
    }


def _listed(changes: dict) -> str:
    return ", ".join(f"{key} {old!r} -> {new!r}" for key, (old, new) in changes.items())


def prepare(cfg: DictConfig) -> None:
    """Before a stage runs: check a resume, or keep a first run's settings; one-line ValueError."""
    if not cfg.resume:
        if cfg.stage in TRAINING_STAGES:
            OmegaConf.save(OmegaConf.create(settings(cfg)), os.path.join(cfg.run_dir, "config_first.yaml"))
        return
    if cfg.stage not in TRAINING_STAGES:
        raise ValueError(
            f"resume=true continues agent training (stage=train_agent or all); stage={cfg.stage} has nothing to resume"
        )
    path = os.path.join(cfg.run_dir, CHECKPOINT)
    if not os.path.isfile(path):
        raise ValueError(f"resume=true, but run_dir={cfg.run_dir} holds no {CHECKPOINT} to resume")
    from obelisk.checkpoint import safe_load  # here: a resume with nothing to resume fails before torch loads

    data = safe_load(path)  # a corrupt or booby-trapped file fails here, in one line naming it
    payload = data.get("payload") if isinstance(data, dict) else None
    if not isinstance(payload, dict) or "episode" not in payload:
        raise ValueError(f"checkpoint {path} is not an Obelisk training checkpoint")
    accept = cfg.get("resume_accept_changes", False)
    if payload.get("config") is None:
        if not accept:
            raise ValueError(
                f"checkpoint {path} records no settings to compare this resume with; "
                "set resume_accept_changes=true to resume it with these"
            )
        changes = {"(settings)": (ABSENT, "this run's")}
    else:
        changes = differences(payload["config"], settings(cfg), schema_defaults())
    if "agent.optim._target_" in changes:
        old, new = changes["agent.optim._target_"]
        raise ValueError(
            f"resume: agent.optim._target_ {old!r} -> {new!r}: a resumed optimiser keeps its kind "
            "(start a new run with train.init_agent instead)"
        )
    if changes and not accept:
        raise ValueError(
            f"resume: the settings differ from those {path} was written with: {_listed(changes)}; "
            "set resume_accept_changes=true to resume with the new ones"
        )
    _record(cfg.run_dir, int(payload["episode"]), changes)


def _record(run_dir: str, episode: int, changes: dict) -> None:
    path = os.path.join(run_dir, "resumes.json")
    resumes = []
    if os.path.isfile(path):
        with open(path) as f:
            resumes = json.load(f)
    resumes.append({"episode": episode, "changes": {k: {"old": old, "new": new} for k, (old, new) in changes.items()}})
    with open(path + ".tmp", "w") as f:
        json.dump(resumes, f, indent=1, default=str)
    os.replace(path + ".tmp", path)


def agent_optim_state(state: dict, n_params: int) -> dict:
    """An optimiser state with only the agent's ``n_params`` parameters.

    Runs with ``agent.loss.reward_prediction_coeff`` (removed after ``5f0bc4c``, 2026-12-18)
    optimised a reward head too; its parameters came after the agent's, in the one group.

    >>> state = {"state": {0: "a", 1: "b", 2: "head"}, "param_groups": [{"lr": 1, "params": [0, 1, 2]}]}
    >>> agent_optim_state(state, 2)
    {'state': {0: 'a', 1: 'b'}, 'param_groups': [{'lr': 1, 'params': [0, 1]}]}
    """
    (group,) = state["param_groups"]
    kept = group["params"][:n_params]
    return {
        **state,
        "state": {k: v for k, v in state["state"].items() if k in kept},
        "param_groups": [{**group, "params": kept}],
    }

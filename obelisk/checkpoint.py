"""Checkpoints written atomically (write to a temporary file, then rename).

A checkpoint is a ``torch.save`` payload with a ``kind`` and a ``signature``
(the sizes that must match to load it). Loading a truncated, corrupt or
mismatched file raises ``CheckpointError`` with a one-line message naming the
file, and never touches it.

>>> import tempfile, os
>>> path = os.path.join(tempfile.mkdtemp(), "ckpt.pt")
>>> save_checkpoint(path, {"w": 1}, kind="agent", signature={"hidden": 8})
>>> load_checkpoint(path, kind="agent", signature={"hidden": 8})["w"]
1
>>> load_checkpoint(path, kind="agent", signature={"hidden": 16})
Traceback (most recent call last):
...
obelisk.checkpoint.CheckpointError: checkpoint ... was saved with hidden=8, this run needs hidden=16
"""

import os
import pickle
import sys
import tempfile

import torch

from obelisk.provenance import code_commit


class CheckpointError(ValueError):
    """A checkpoint that cannot be used by this run."""


def non_finite(obj, skip: tuple = (), where: str = "") -> str | None:
    """The first key path in ``obj`` (nested dicts and lists) to a floating tensor holding inf or nan,
    leaving out the top-level keys in ``skip``; None if every one is finite.

    >>> non_finite({"agent": {"w": torch.ones(2)}, "optim": [torch.tensor([1.0, float("nan")])]})
    'optim[0]'
    >>> non_finite({"scores": torch.tensor([float("nan")])}, skip=("scores",)) is None
    True
    """
    if isinstance(obj, torch.Tensor):
        return None if not obj.is_floating_point() or bool(torch.isfinite(obj).all()) else where
    if isinstance(obj, dict):
        items = obj.items()
    elif isinstance(obj, (list, tuple)):
        items = enumerate(obj)
    else:
        return None
    for key, value in items:
        if key in skip:
            continue
        path = f"{where}[{key}]" if isinstance(key, int) else f"{where}.{key}" if where else str(key)
        found = non_finite(value, (), path)
        if found is not None:
            return found
    return None


def _refuse_non_finite(obj, path: str, skip: tuple) -> None:
    bad = non_finite(obj, skip)
    if bad is not None:
        raise FloatingPointError(f"{bad} holds inf or nan: not written to {path}, which keeps what it held")


def atomic_save(obj, path: str, may_be_nan: tuple = ()) -> None:
    """``torch.save`` to a temporary file beside ``path``, then rename: a crash leaves the old file intact.

    A floating tensor holding inf or nan (outside the top-level keys ``may_be_nan``) is refused
    with FloatingPointError before anything is written, so a good file is never replaced by a
    diverged one.
    """
    _refuse_non_finite(obj, path, may_be_nan)
    directory = os.path.dirname(os.path.abspath(path))
    os.makedirs(directory, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=directory, prefix=".tmp-", suffix=".pt")
    try:
        with os.fdopen(fd, "wb") as f:
            torch.save(obj, f)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def safe_load(path: str, map_location="cpu"):
    """``torch.load`` with ``weights_only=True``: tensors and plain containers only, never code.

    A file that would run code when unpickled (a booby-trapped checkpoint) is refused, and so
    is a truncated or corrupt one; either way CheckpointError names the file in one line.
    """
    if not os.path.isfile(path):
        raise CheckpointError(f"checkpoint {path} does not exist")
    try:
        return torch.load(path, map_location=map_location, weights_only=True)
    except pickle.UnpicklingError as err:
        if "weights_only" in str(err) or "Weights only" in str(err):
            raise CheckpointError(
                f"checkpoint {path} is refused: it holds objects other than weights, which loading would run as code"
            ) from None
        raise CheckpointError(f"checkpoint {path} is corrupt (UnpicklingError)") from None
    except Exception as err:  # torch raises many kinds on a truncated zip
        raise CheckpointError(f"checkpoint {path} is truncated or corrupt ({type(err).__name__})") from None


# Signature keys added after checkpoints were shipped, and what an older file without them means.
# A key the file has and this run does not ask for (such as a removed knob's) is not checked.
SIGNATURE_DEFAULTS = {"egocentric_radius": 0}


def save_checkpoint(path: str, payload: dict, kind: str, signature: dict, may_be_nan: tuple = ()) -> None:
    """Write ``payload`` to ``path`` atomically, with its kind and signature; its tensors must be finite,
    except under the payload keys ``may_be_nan`` (``atomic_save``)."""
    _refuse_non_finite(payload, path, may_be_nan)
    atomic_save({"kind": kind, "signature": signature, "payload": payload}, path, may_be_nan=("payload",))


def load_checkpoint(path: str, kind: str, signature: dict | None = None) -> dict:
    """Load what ``save_checkpoint`` wrote; CheckpointError if unusable."""
    if not os.path.isfile(path):
        raise CheckpointError(f"checkpoint {path} does not exist")
    data = safe_load(path)
    if not isinstance(data, dict) or "payload" not in data:
        raise CheckpointError(f"checkpoint {path} is not an Obelisk checkpoint")
    if data.get("kind") != kind:
        raise CheckpointError(f"checkpoint {path} holds a {data.get('kind')!r}, expected {kind!r}")
    for key, want in (signature or {}).items():
        have = data["signature"].get(key, SIGNATURE_DEFAULTS.get(key))
        if have != want:
            raise CheckpointError(f"checkpoint {path} was saved with {key}={have}, this run needs {key}={want}")
    return data["payload"]


def platform() -> dict:
    """The numeric platform a run computed on. Training is deterministic under a seed on one machine, but
    float kernels differ between torch versions and CPU instruction sets, so the same commit and seed can
    train other weights elsewhere (``docs/results.md``, "The corner rooms again")."""
    return {
        "torch": str(torch.__version__),  # a plain str: TorchVersion would not load under weights_only
        "cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "threads": torch.get_num_threads(),
    }


def manifest(cfg, **extra) -> dict:
    """What produced an artefact: the command, seed, git commit, numeric platform and the given metrics."""
    return {
        "command": "python run.py " + " ".join(sys.argv[1:]),
        "seed": int(cfg.seed),
        "git_commit": code_commit(),
        "platform": platform(),
        **extra,
    }

"""World-model checkpoints: one ``torch.save`` file holding the sizes, the weights and a manifest.

Written atomically (a temporary file in the same folder, then ``os.replace``), so a crash
never leaves a half-written checkpoint under the real name. Loading checks the file's sizes
against the config's and turns any unreadable file into a one-line ValueError naming it.

>>> import tempfile, os
>>> model = WorldModel(16, 16, latent_bits=4)
>>> path = os.path.join(tempfile.mkdtemp(), "wm.pt")
>>> save_worldmodel(path, model, {"episodes": 10})
>>> loaded, meta = load_worldmodel(path, sizes={"hidden_autoencoder": 16})
>>> meta["episodes"], loaded.sizes["latent_bits"]
(10, 4)
"""

from collections.abc import Mapping


from obelisk.checkpoint import atomic_save, safe_load
from obelisk.worldmodel.nets import WorldModel

FORMAT = "obelisk-worldmodel/1"


def save_worldmodel(path: str, model: WorldModel, meta: Mapping | None = None) -> None:
    """Write ``model`` (sizes and weights) and ``meta`` (plain values: a manifest) to ``path``."""
    payload = {
        "format": FORMAT,
        "sizes": dict(model.sizes),
        "meta": dict(meta or {}),
        "state_dict": {k: v.detach().cpu() for k, v in model.state_dict().items()},
    }
    atomic_save(payload, path)


def _one_line(error: BaseException) -> str:
    text = str(error).strip().splitlines()
    return f"{type(error).__name__}: {text[0]}" if text else type(error).__name__


def load_worldmodel(path: str, sizes: Mapping | None = None, map_location="cpu") -> tuple[WorldModel, dict]:
    """``(model, meta)`` from ``path``; ``sizes`` (e.g. the config's) must match the file's.

    Raises a one-line ValueError naming ``path`` when the file is truncated, corrupt, of
    another format, or its sizes differ from ``sizes``.
    """
    payload = safe_load(path, map_location)
    if not isinstance(payload, dict) or payload.get("format") != FORMAT:
        raise ValueError(f"{path}: not a world-model checkpoint (expected format {FORMAT})")
    stored = {"decoder_kernel": 0, **payload["sizes"]}  # files before commit 3fc1563 (2026-12-17) have none
    wrong = {k: (stored.get(k), v) for k, v in (sizes or {}).items() if stored.get(k) != v}
    if wrong:
        detail = ", ".join(f"{k}={got} in the file but {want} in the config" for k, (got, want) in wrong.items())
        raise ValueError(f"{path}: world-model sizes do not match the config: {detail}")
    model = WorldModel(**stored)
    try:
        model.load_state_dict(payload["state_dict"])
    except (RuntimeError, KeyError) as error:
        raise ValueError(f"{path}: weights do not fit the stored sizes ({_one_line(error)})") from None
    return model.to(map_location).eval(), payload["meta"]

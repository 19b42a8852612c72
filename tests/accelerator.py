"""A stand-in accelerator for a CPU-only torch: tensors that say they live on another device.

``on_accelerator`` runs code with every tensor made on ``ACCEL`` (or moved there) tagged with
that device while its values are computed on the CPU, and fails any op that mixes a tagged
tensor with a CPU one the way CUDA does: a ``DeviceMismatch`` naming the op. Only what CUDA
itself moves or reads across devices passes: copies, ``.to``/``.cpu()``, CPU index tensors in
advanced indexing (here any CPU argument of an indexing op: a little more than CUDA allows),
and 0-dim CPU tensors as scalars.

Why not ``torch._subclasses.fake_tensor.FakeTensorMode``? On a CPU-only torch (2.13) it makes
fake CUDA tensors, but Python's indexing and ``Tensor.to`` then need a CUDA device guard that
such a build does not register ("PyTorch is not linked with support for cuda devices"), and
fake tensors hold no values: TorchRL's own reset and primer code branches on them
(``done.any()``), as do ``.item()`` and masks. The "meta" device has no values either, and lets
a CPU index or source through ``index_select`` and ``scatter_``. Here the device is PyTorch's
``lazy`` type, whose device guard the CPU build registers, and the values are real, so every op
of a step runs.

No stand-in device has a ``torch.Generator``: the fixture replaces the draws of
``obelisk.env.randomness`` by CPU draws moved to the asked device, after checking that the
generator was made for that device (as CUDA requires), and the mode refuses any other draw
that passes a generator to an op on ``ACCEL``.
"""

import contextlib

import torch
from torch.utils._python_dispatch import TorchDispatchMode
from torch.utils._pytree import tree_flatten, tree_map

from obelisk.env import agent_input, randomness, tables

ACCEL = torch.device("lazy")
CPU = torch.device("cpu")
aten = torch.ops.aten

# Ops that CUDA runs on tensors of two devices.
CROSS_DEVICE = {
    aten.copy_.default,
    aten._to_copy.default,
    aten._copy_from.default,
    aten._copy_from_and_resize.default,
    aten._foreach_copy_.default,
    aten.index.Tensor,
    aten.index_put_.default,
    aten.index_put.default,
    aten._index_put_impl_.default,
}
# What ``.item()``, ``bool()`` and ``torch.equal`` read: plain Python values.
SCALAR_OUT = {aten._local_scalar_dense.default, aten.is_nonzero.default, aten.equal.default}


class DeviceMismatch(RuntimeError):
    """An op mixed devices, as CUDA refuses."""


class Tagged(torch.Tensor):
    """A tensor reported on ``ACCEL`` whose values (``elem``) live on the CPU."""

    __torch_function__ = torch._C._disabled_torch_function_impl

    @staticmethod
    def __new__(cls, elem: torch.Tensor):
        return torch.Tensor._make_wrapper_subclass(
            cls,
            elem.shape,
            strides=elem.stride(),
            storage_offset=elem.storage_offset(),
            dtype=elem.dtype,
            layout=elem.layout,
            device=ACCEL,
            requires_grad=elem.requires_grad,
        )

    def __init__(self, elem: torch.Tensor):
        self.elem = elem

    def tolist(self):  # CUDA tensors allow it; torch refuses it for subclasses
        return self.cpu().tolist()

    def __repr__(self):
        return f"Tagged({self.elem!r})"

    @classmethod
    def __torch_dispatch__(cls, func, types, args=(), kwargs=None):
        raise RuntimeError(f"{func} on a tagged tensor outside on_accelerator")


def _device(x: torch.Tensor) -> torch.device:
    return ACCEL if isinstance(x, Tagged) else x.device


def _common_device(func, tensors: list) -> torch.device:
    """The device of ``func``'s tensor arguments; a DeviceMismatch if they disagree (as on CUDA)."""
    devices = {_device(t) for t in tensors if isinstance(t, Tagged) or t.dim() > 0}  # CPU scalars go anywhere
    if len(devices) > 1 and func not in CROSS_DEVICE:
        raise DeviceMismatch(f"{func} mixes tensors on {' and '.join(sorted(map(str, devices)))}")
    return ACCEL if ACCEL in devices else CPU


def _written(func, args, kwargs):
    """The arguments an in-place or ``out=`` op writes and returns, else None."""
    schema = func._schema
    if not schema.returns or not all(r.alias_info is not None and r.alias_info.is_write for r in schema.returns):
        return None
    written = [
        (i, a.name) for i, a in enumerate(schema.arguments) if a.alias_info is not None and a.alias_info.is_write
    ]
    given = [args[i] if i < len(args) else kwargs[name] for i, name in written]
    return given[0] if len(schema.returns) == 1 else tuple(given)


class _Mode(TorchDispatchMode):
    """Runs every op on the CPU values, checks devices and tags what lands on ``ACCEL``."""

    def __torch_dispatch__(self, func, types, args=(), kwargs=None):
        kwargs = dict(kwargs or {})
        tensors = [x for x in tree_flatten((args, kwargs))[0] if isinstance(x, torch.Tensor)]
        common = _common_device(func, tensors)
        asked = kwargs.get("device")
        out_device = common if asked is None else torch.device(asked)
        if out_device.type == ACCEL.type:
            out_device = ACCEL
            if asked is not None:
                kwargs["device"] = CPU
        if kwargs.get("generator") is not None and out_device != CPU:
            raise DeviceMismatch(f"{func} draws on {out_device} with a CPU generator")
        unwrap = lambda x: x.elem if isinstance(x, Tagged) else x  # noqa: E731
        out = func(*tree_map(unwrap, args), **tree_map(unwrap, kwargs))
        if func in SCALAR_OUT:
            return out
        written = _written(func, args, kwargs)
        if written is not None:
            return written
        if out_device != ACCEL:
            return out
        return tree_map(lambda x: Tagged(x) if isinstance(x, torch.Tensor) else x, out)


class StandInGenerator:
    """A CPU generator standing for one made on ``device`` (no stand-in device has generators)."""

    def __init__(self, device, seed: int):
        self.device, self.cpu = torch.device(device), torch.Generator().manual_seed(int(seed))

    def manual_seed(self, seed: int) -> "StandInGenerator":
        self.cpu.manual_seed(int(seed))
        return self

    def get_state(self) -> torch.Tensor:
        return self.cpu.get_state()

    def set_state(self, state: torch.Tensor) -> None:
        self.cpu.set_state(state)


def _on(device) -> torch.device:
    device = torch.device("cpu" if device is None else device)
    return ACCEL if device.type == ACCEL.type else device


def _checked(generator: StandInGenerator, device) -> torch.device:
    if _on(generator.device) != _on(device):
        raise DeviceMismatch(f"a generator made on {generator.device} draws on {_on(device)}")
    return _on(device)


def stand_in_draws(monkeypatch) -> None:
    """``obelisk.env.randomness`` with stand-in generators and checked, CPU-drawn draws."""
    real = {name: getattr(randomness, name) for name in ("random_words", "uniform", "bernoulli", "categorical")}
    monkeypatch.setattr(randomness, "make_generator", StandInGenerator)
    monkeypatch.setattr(
        randomness, "random_words", lambda n, g, device: real["random_words"](n, g.cpu, CPU).to(_checked(g, device))
    )
    monkeypatch.setattr(
        randomness, "uniform", lambda shape, g, device: real["uniform"](shape, g.cpu, CPU).to(_checked(g, device))
    )
    monkeypatch.setattr(
        randomness, "bernoulli", lambda probs, g: real["bernoulli"](probs.cpu(), g.cpu).to(_checked(g, probs.device))
    )
    monkeypatch.setattr(
        randomness,
        "categorical",
        lambda probs, g: real["categorical"](probs.cpu(), g.cpu).to(_checked(g, probs.device)),
    )


def _clear_device_caches() -> None:
    """Tables are cached per device: none made in the mode may outlive it."""
    for cached in (tables.layout, tables.act_table, agent_input.field_rows):
        cached.cache_clear()


@contextlib.contextmanager
def on_accelerator(monkeypatch):
    """Run the block with ``ACCEL`` as a device (see the top); yields ``ACCEL``."""
    stand_in_draws(monkeypatch)
    _clear_device_caches()
    lift = torch._C._only_lift_cpu_tensors()
    torch._C._set_only_lift_cpu_tensors(True)  # torch.tensor(data, device=ACCEL) builds on the CPU first
    try:
        with _Mode():
            yield ACCEL
    finally:
        torch._C._set_only_lift_cpu_tensors(lift)
        _clear_device_caches()

"""Which device a run uses: ``device=auto`` or a device this torch can use, refused in one line otherwise.

>>> resolve_device("cpu")
device(type='cpu')
>>> check_device("gpu")
Traceback (most recent call last):
...
ValueError: device='gpu' is unknown; use auto, cpu, cuda or cuda:N
"""

import torch


def check_device(name: str) -> None:
    """A one-line ValueError unless ``name`` is ``auto`` or a device this torch can use."""
    if name == "auto":
        return
    try:
        device = torch.device(name)
    except RuntimeError:
        raise ValueError(f"device={name!r} is unknown; use auto, cpu, cuda or cuda:N") from None
    if device.type != "cuda":
        return
    if torch.version.cuda is None:
        raise ValueError(f"device={name!r} is not available: this torch ({torch.__version__}) has no CUDA")
    count = torch.cuda.device_count()
    if count == 0 or (device.index or 0) >= count:
        raise ValueError(
            f"device={name!r} is not available: this torch ({torch.__version__}) sees {count} CUDA device(s)"
        )


def resolve_device(name: str) -> torch.device:
    """``auto``: CUDA when there is one, else the CPU; any other name must be usable here
    (``check_device``: a one-line ValueError, not a traceback at the first tensor)."""
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    check_device(name)
    return torch.device(name)

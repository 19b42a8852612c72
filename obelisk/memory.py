"""Keep freed large blocks in the process heap, so that each step's fresh tensors reuse warm pages.

At batch 5000 an env step returns a fresh 16.7 MB agent input, and every rollout step allocates
tensors of the batch's size. glibc serves blocks this large with ``mmap`` and gives them back to
the system when they are freed (or trims them off the top of the heap), so the next step's block
is faulted in again page by page: about a thousand minor page faults a step at batch 5000, in
most runs. ``keep_freed_blocks`` raises glibc's mmap and trim thresholds
(``mallopt``) so that such blocks stay mapped and are reused. Values are unchanged, only where
they live: results are the same bit for bit. The price is resident memory: up to
``TRIM_THRESHOLD`` of freed memory stays with the process.

``run.py`` calls it before any stage. ``benchmarks/env_throughput.py`` times the env with glibc's
default behaviour first and then with this, in the same process (``kept_blocks_speedup``);
``benchmarks/train_throughput.py`` calls it first, as ``run.py`` does. Elsewhere than glibc
(macOS, musl) it does nothing and returns False.

>>> isinstance(keep_freed_blocks(), bool)
True
"""

import ctypes
import ctypes.util
import functools

M_TRIM_THRESHOLD, M_MMAP_THRESHOLD = -1, -3  # glibc's malloc.h
MMAP_THRESHOLD = 64 << 20  # blocks below this come from the heap: every batch-5000 tensor
TRIM_THRESHOLD = 1 << 30  # the heap keeps up to this much freed memory at its top


@functools.lru_cache(maxsize=1)
def _libc():
    name = ctypes.util.find_library("c")
    try:
        libc = ctypes.CDLL(name) if name else None
    except OSError:
        return None
    return libc if libc is not None and hasattr(libc, "mallopt") else None


def keep_freed_blocks() -> bool:
    """Set glibc's mmap and trim thresholds for this process; True where it took effect."""
    libc = _libc()
    if libc is None:
        return False
    return bool(libc.mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD)) and bool(libc.mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD))

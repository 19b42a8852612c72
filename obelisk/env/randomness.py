"""Every random draw of the envs and the imaginations, and the generators they draw from.

A draw takes a ``torch.Generator`` on the device of the tensor it fills: PyTorch refuses a
CPU generator for a CUDA tensor, and a CUDA one for a CPU tensor. Making and using the
generators in this one module keeps each on its env's device, and gives
``tests/test_device.py`` (whose stand-in accelerator has no generators) one place to replace
them, so that it can check every other op of a step there.

>>> g = make_generator("cpu", seed=0)
>>> uniform((2, 3), g, "cpu").shape, random_words(5, g, "cpu").dtype
(torch.Size([2, 3]), torch.int32)
"""

import torch


def make_generator(device: torch.device | str, seed: int) -> torch.Generator:
    """A generator on ``device``, seeded with ``seed``."""
    return torch.Generator(device=device).manual_seed(int(seed))


def random_words(n: int, generator: torch.Generator, device: torch.device | str) -> torch.Tensor:
    """``[n]`` int32 words from ``random_()`` (non-negative, uniform over 31 bits), on ``device``."""
    return torch.empty(n, dtype=torch.int32, device=device).random_(generator=generator)


def uniform(shape: tuple | torch.Size, generator: torch.Generator, device: torch.device | str) -> torch.Tensor:
    """Float32 uniforms in ``[0, 1)`` of ``shape``, on ``device``."""
    return torch.rand(shape, generator=generator, device=device)


def bernoulli(probs: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """0/1 floats, each 1 with its probability in ``probs`` (on ``probs``' device)."""
    return torch.bernoulli(probs, generator=generator)


def categorical(probs: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """``[B]`` int64: one index drawn from each row of ``probs`` ``[B, K]``."""
    return torch.multinomial(probs, 1, generator=generator).squeeze(1)

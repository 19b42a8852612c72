"""How ``WorldModelEnv`` turns D's per-bit logits into the next binary observation.

* ``threshold`` (the paper, the default): each bit is on where D says p > 0.5.
* ``sample``: each bit is drawn with D's p (session 16; it does not keep the mobs).
* ``counts`` (not in the paper; session 21): as ``threshold``, except the four character
  planes. D hedges a mob's move over its five possible cells, each below 0.5, so
  ``threshold`` erases it (``docs/results.md``, "imagined mobs vanish"). Here each character
  plane keeps as many cells as the previous observation held, D's most likely ones: no
  imagined character vanishes, and none dies either (so an imagined angel kills no zombie).
  Where D gives no cell any weight, a character stays in its previous cell.

>>> prev = torch.zeros(1, C.BINARY_SIZE)
>>> prev[0, plane(C.ZOMBIE)][40] = 1.0                 # one zombie, centre cell
>>> probs = torch.full((1, C.BINARY_SIZE), 1e-4)
>>> probs[0, plane(C.ZOMBIE)][[31, 39, 40, 41, 49]] = torch.tensor([0.1, 0.3, 0.2, 0.2, 0.2])
>>> logits = torch.logit(probs)
>>> int(threshold(logits)[0, plane(C.ZOMBIE)].sum())  # every cell below 0.5: the zombie is gone
0
>>> kept = keep_counts(prev, logits)[0, plane(C.ZOMBIE)]
>>> kept.nonzero().flatten().tolist()                  # one zombie, at D's most likely cell
[39]
"""

import torch

from obelisk.env import cells as C

BINARISATIONS = ("threshold", "sample", "counts")


def plane(code: int) -> slice:
    """The slice of cell code ``code``'s 81-bit plane in a binary observation."""
    return slice((code - 1) * C.N_CELLS, code * C.N_CELLS)


def threshold(logits: torch.Tensor) -> torch.Tensor:
    """Each bit on where its probability is above 0.5."""
    return (logits > 0).float()


def sample(logits: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """Each bit drawn with its own probability."""
    return torch.bernoulli(torch.sigmoid(logits), generator=generator)


def top_cells(scores: torch.Tensor, counts: torch.Tensor) -> torch.Tensor:
    """``[B, 81]`` 0/1: the ``counts[b]`` highest-scoring cells of each row (ties: lowest index)."""
    order = torch.sort(scores, dim=-1, descending=True, stable=True).indices
    rank = torch.empty_like(order).scatter_(-1, order, torch.arange(scores.shape[-1]).expand_as(order))
    return (rank < counts[:, None]).float()


def keep_counts(prev_obs: torch.Tensor, logits: torch.Tensor) -> torch.Tensor:
    """``threshold(logits)`` with each character plane holding its previous count (see above)."""
    obs = threshold(logits)
    for code in C.CHARACTERS:
        scores, was = torch.sigmoid(logits[:, plane(code)]), prev_obs[:, plane(code)]
        obs[:, plane(code)] = top_cells(scores + 1e-6 * was, was.sum(-1).long())  # ties: stay put
    return obs


def binarise(how: str, prev_obs: torch.Tensor, logits: torch.Tensor,
             generator: torch.Generator | None = None) -> torch.Tensor:
    """The next binary observation from D's ``logits``, by the method ``how`` (``BINARISATIONS``)."""
    if how == "threshold":
        return threshold(logits)
    if how == "sample":
        return sample(logits, generator)
    if how == "counts":
        return keep_counts(prev_obs, logits)
    raise ValueError(f"thinking.binarise={how!r} is unknown; choose one of {', '.join(BINARISATIONS)}")

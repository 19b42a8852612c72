"""How ``WorldModelEnv`` turns D's per-bit logits into the next binary observation.

* ``threshold`` (the paper, the default): each bit is on where D says p > 0.5.
* ``sample`` (not in the paper; ``4834a60``): each bit is drawn with D's p (it does not keep the mobs).
* ``counts`` (not in the paper; ``7b0dd05``): as ``threshold``, except the four character
  planes. D hedges a mob's move over its five possible cells, each below 0.5, so
  ``threshold`` erases it (``docs/findings.md``, E3: "Do imagined mobs vanish?"). Here each character
  plane keeps as many cells as the previous observation held, D's most likely ones: no
  imagined character vanishes, and none dies either (so an imagined angel kills no zombie).
  Where D gives no cell any weight, a character stays in its previous cell.
* ``moves`` (not in the paper; ``2fd6666``): as ``threshold``, except the four character
  planes. Each character of the previous observation takes one step, drawn from D's
  probabilities of its own cell and its four neighbours (where D gives none any weight, it
  stays). As in the simulator, a step is taken only into a cell that was empty and that no
  other character wants. So imagined characters walk as D expects instead of vanishing or
  freezing; none dies either.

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
>>> moved = take_moves(prev, logits, torch.Generator().manual_seed(0))[0, plane(C.ZOMBIE)]
>>> int(moved.sum()), moved.nonzero().item() in (31, 39, 40, 41, 49)   # one zombie, one step at most
(1, True)
"""

import torch

from obelisk.choices import BINARISATIONS
from obelisk.env import cells as C
from obelisk.env import randomness


# A character's five possible steps on the 9x9 grid: stay, up, down, left, right (row, column).
STEPS = ((0, 0), (-1, 0), (1, 0), (0, -1), (0, 1))


def plane(code: int) -> slice:
    """The slice of cell code ``code``'s 81-bit plane in a binary observation."""
    return slice((code - 1) * C.N_CELLS, code * C.N_CELLS)


def threshold(logits: torch.Tensor) -> torch.Tensor:
    """Each bit on where its probability is above 0.5."""
    return (logits > 0).float()


def sample(logits: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """Each bit drawn with its own probability."""
    return randomness.bernoulli(torch.sigmoid(logits), generator)


def top_cells(scores: torch.Tensor, counts: torch.Tensor) -> torch.Tensor:
    """``[B, 81]`` 0/1: the ``counts[b]`` highest-scoring cells of each row (ties: lowest index)."""
    order = torch.sort(scores, dim=-1, descending=True, stable=True).indices
    positions = torch.arange(scores.shape[-1], device=scores.device).expand_as(order)
    rank = torch.empty_like(order).scatter_(-1, order, positions)
    return (rank < counts[:, None]).float()


def keep_counts(prev_obs: torch.Tensor, logits: torch.Tensor) -> torch.Tensor:
    """``threshold(logits)`` with each character plane holding its previous count (see above)."""
    obs = threshold(logits)
    for code in C.CHARACTERS:
        scores, was = torch.sigmoid(logits[:, plane(code)]), prev_obs[:, plane(code)]
        obs[:, plane(code)] = top_cells(scores + 1e-6 * was, was.sum(-1).long())  # ties: stay put
    return obs


def grid(planes: torch.Tensor) -> torch.Tensor:
    """``[..., 81]`` as ``[..., 9, 9]``."""
    return planes.reshape(*planes.shape[:-1], C.SIZE, C.SIZE)


def neighbour_weights(planes: torch.Tensor) -> torch.Tensor:
    """``[..., 5, 9, 9]`` from ``[..., 81]``: each cell's value at each of its five steps' cells (0 off the grid)."""
    n, padded = C.SIZE, torch.nn.functional.pad(grid(planes), (1, 1, 1, 1))
    return torch.stack([padded[..., 1 + dr : 1 + dr + n, 1 + dc : 1 + dc + n] for dr, dc in STEPS], -3)


def shifted(cells: torch.Tensor, dr: int, dc: int) -> torch.Tensor:
    """``[..., 9, 9]`` with each cell's value carried to the cell ``(dr, dc)`` away (off the grid: lost)."""
    n, out = C.SIZE, cells.new_zeros(*cells.shape[:-2], C.SIZE + 2, C.SIZE + 2)
    out[..., 1 + dr : 1 + dr + n, 1 + dc : 1 + dc + n] = cells
    return out[..., 1:-1, 1:-1]


def draw_steps(probs: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """``[..., 9, 9]``: the index in ``STEPS`` each cell draws, in proportion to D's ``probs`` ``[..., 81]``."""
    weights = neighbour_weights(probs)
    weights[..., 0, :, :] += 1e-6  # no weight anywhere: stay put
    uniform = randomness.uniform(weights.shape, generator, weights.device).clamp_min_(1e-12)
    scores = weights.log() - (-uniform.log()).log()  # Gumbel-max: a draw from the weights
    return scores.movedim(-3, -1).contiguous().argmax(-1)  # 10x faster than argmax(-3), same result


def take_moves(prev_obs: torch.Tensor, logits: torch.Tensor, generator: torch.Generator) -> torch.Tensor:
    """``threshold(logits)`` with each character stepped as D expects, by the simulator's rule (see above)."""
    obs, planes = threshold(logits), [plane(code) for code in C.CHARACTERS]
    was = grid(torch.stack([prev_obs[:, p] for p in planes], 1))  # [B, 4, 9, 9]
    choice = draw_steps(torch.stack([torch.sigmoid(logits[:, p]) for p in planes], 1), generator)
    wishes = [was * (choice == k) for k in range(1, len(STEPS))]
    arrivals = sum(shifted(w, *STEPS[k + 1]).sum(1) for k, w in enumerate(wishes))
    occupied = grid(prev_obs[:, : C.N_PLANES * C.N_CELLS].view(-1, C.N_PLANES, C.N_CELLS).amax(1))
    free = ((arrivals == 1) & (occupied == 0)).float()  # into cells empty before, wanted by one
    now = was * (choice == 0)
    for k, wish in enumerate(wishes):
        granted = wish * neighbour_weights(free.flatten(1))[:, None, k + 1]
        now = now + (wish - granted) + shifted(granted, *STEPS[k + 1])
    for i, p in enumerate(planes):
        obs[:, p] = now[:, i].flatten(1)
    return obs


def binarise(
    how: str, prev_obs: torch.Tensor, logits: torch.Tensor, generator: torch.Generator | None = None
) -> torch.Tensor:
    """The next binary observation from D's ``logits``, by the method ``how`` (``BINARISATIONS``)."""
    if how == "threshold":
        return threshold(logits)
    if how == "sample":
        return sample(logits, generator)
    if how == "counts":
        return keep_counts(prev_obs, logits)
    if how == "moves":
        return take_moves(prev_obs, logits, generator)
    raise ValueError(f"thinking.binarise={how!r} is unknown; choose one of {', '.join(BINARISATIONS)}")

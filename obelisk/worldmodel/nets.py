"""The world model's networks (paper, appendix "World model").

* ``TransitionEncoder`` E(s_t, a_t, r_t, s_t+1) -> 12 sigmoid units z, thresholded at 0.5 into
  the binary latent l, passed on straight-through as ``l.detach() + z - z.detach()``.
* ``Decoder`` D(s_t, a_t, l) -> next binary observation (logits; the loss is MSE on
  ``sigmoid(logits)``) and the reward.
* ``NextLatentPredictor`` P(s_t, a_t; LSTM state) -> logits over the ``2**12`` latents.

Three additions to the paper's text, each found to help the small (cpu preset) model learn
(random-policy data from a 9x9 room, hidden 128, 7500 steps; one seed): without them E's
latent collapsed to 1-4 codes and under 2% of transitions decoded exactly; with only the
first, 15% (649 codes); with all three, 36% (943 codes), bit error 0.0013 against 0.0046
for copying s_t.

1. E's 12 pre-sigmoid units are batch-normalised (no affine), so every bit starts, and
   stays, near its 0.5 threshold across transitions instead of drifting to a constant.
2. E also sees s_t+1 - s_t (a function of its inputs): the few changed bits, up front.
3. D adds a learnt per-bit gain times s_t (as +-1) to its logits: most bits persist. The
   gain starts at ``COPY_GAIN_INIT`` = 5, not 0: sigmoid(5) = 0.993, so D starts as a copy
   of s_t. From 0, on a trained agent's episodes (``small`` sizes, 1,500 steps), D never
   learnt to copy the bits that are rarely 1 (a rare task's walls): bit error 0.0205
   against 0.0076 for copying s_t; from 5, 0.0068.

One more, off by default (``decoder_kernel`` = 0; not in the paper, ``3fc1563``): a ``decoder_kernel`` x
``decoder_kernel`` convolution over s_t's ten cell planes, also added to D's logits and
starting at zero. Mobs move one cell at a time, by the same rule everywhere on the grid;
the per-bit gain and the MLP never learnt it (on the test task and on training tasks
alike, world model 721b596 gives a zombie's four neighbour cells p < 0.01, against the
simulator's 0.9 chance that it moves), and a convolution shares one rule across cells.

Observations are the 816-value ``binary_obs`` of ``obelisk.env.cells``; actions are one-hot
over 9. Bit order of a latent index: unit ``k`` of l has weight ``2**k`` (unit 0 is the least
significant bit).

>>> bits = index_to_bits(torch.tensor([0, 1, 6, 4095]), 12)
>>> bits[2, :4].tolist()
[0.0, 1.0, 1.0, 0.0]
>>> bits_to_index(bits).tolist()
[0, 1, 6, 4095]
>>> model = WorldModel(hidden_autoencoder=16, hidden_predictor=16, latent_bits=4)
>>> s, a = torch.zeros(3, 816), torch.eye(9)[:3]
>>> latent = model.encoder(s, a, torch.zeros(3), s)
>>> obs_logits, reward = model.decoder(s, a, latent)
>>> obs_logits.shape, reward.shape
(torch.Size([3, 816]), torch.Size([3]))
>>> logits, state = model.predictor(s[:, None], a[:, None])
>>> logits.shape
torch.Size([3, 1, 16])
"""

import torch
from torch import nn

from obelisk.env import cells as C

COPY_GAIN_INIT = 5.0  # D's per-bit gain on s_t at initialisation: it starts by copying (see top)


def bits_to_index(bits: torch.Tensor) -> torch.Tensor:
    """``[..., n]`` 0/1 values -> ``[...]`` int64 index, unit ``k`` weighing ``2**k``."""
    weights = 2 ** torch.arange(bits.shape[-1], device=bits.device)
    return ((bits > 0.5).long() * weights).sum(-1)


def index_to_bits(index: torch.Tensor, n_bits: int) -> torch.Tensor:
    """``[...]`` int64 index -> ``[..., n_bits]`` float 0/1, the inverse of ``bits_to_index``."""
    weights = 2 ** torch.arange(n_bits, device=index.device)
    return ((index.unsqueeze(-1) // weights) % 2).float()


class ResidualBlock(nn.Module):
    """``skip(x) + Linear(ReLU(Linear(x)))``; ``skip`` projects when the width changes."""

    def __init__(self, in_features: int, hidden: int):
        super().__init__()
        self.inner = nn.Sequential(nn.Linear(in_features, hidden), nn.ReLU(), nn.Linear(hidden, hidden))
        self.skip = nn.Identity() if in_features == hidden else nn.Linear(in_features, hidden, bias=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.skip(x) + self.inner(x)


def residual_stack(in_features: int, hidden: int, n_blocks: int = 2) -> nn.Sequential:
    """``n_blocks`` residual blocks of width ``hidden``, then a ReLU for the head."""
    blocks = [ResidualBlock(in_features if i == 0 else hidden, hidden) for i in range(n_blocks)]
    return nn.Sequential(*blocks, nn.ReLU())


class TransitionEncoder(nn.Module):
    """E(s_t, a_t, r_t, s_t+1) -> straight-through binary latent (forward value exactly 0/1).

    The batch norm uses batch statistics in ``train()`` mode and running ones in ``eval()``.
    """

    def __init__(
        self, obs_size: int = C.BINARY_SIZE, n_actions: int = C.N_ACTIONS, hidden: int = 800, latent_bits: int = 12
    ):
        super().__init__()
        self.body = residual_stack(3 * obs_size + n_actions + 1, hidden)
        self.bottleneck = nn.Linear(hidden, latent_bits)
        self.centre = nn.BatchNorm1d(latent_bits, affine=False)  # keeps bits in use (see top)

    def probabilities(self, obs, action, reward, next_obs) -> torch.Tensor:
        """z: the bottleneck's sigmoid activations, ``[B, latent_bits]``."""
        x = torch.cat([obs, action, reward.unsqueeze(-1), next_obs, next_obs - obs], dim=-1)
        pre = self.bottleneck(self.body(x))  # [..., latent_bits]: flattened for the batch norm
        return torch.sigmoid(self.centre(pre.flatten(0, -2)).view_as(pre))

    def forward(self, obs, action, reward, next_obs) -> torch.Tensor:
        z = self.probabilities(obs, action, reward, next_obs)
        latent = (z > 0.5).float()
        # Straight-through: value exactly l (z - z.detach() is exactly 0), gradient of z.
        return latent.detach() + (z - z.detach())


class Decoder(nn.Module):
    """D(s_t, a_t, l) -> (next binary obs logits ``[B, obs_size]``, reward ``[B]``)."""

    def __init__(
        self,
        obs_size: int = C.BINARY_SIZE,
        n_actions: int = C.N_ACTIONS,
        hidden: int = 800,
        latent_bits: int = 12,
        kernel: int = 0,
    ):
        super().__init__()
        self.obs_size = obs_size
        self.body = residual_stack(obs_size + n_actions + latent_bits, hidden)
        self.head = nn.Linear(hidden, obs_size + 1)
        # Per-bit gain of s_t straight into the logits: most bits persist, so the blocks
        # need only model the change (and a small hidden size need not carry 816 bits).
        self.copy_gain = nn.Parameter(torch.full((obs_size,), COPY_GAIN_INIT))
        self.local = None
        if kernel:  # one local rule for every cell (see top); zero: D starts as before
            self.local = nn.Conv2d(C.N_PLANES, C.N_PLANES, kernel, padding=kernel // 2)
            nn.init.zeros_(self.local.weight), nn.init.zeros_(self.local.bias)

    def forward(self, obs, action, latent):
        out = self.head(self.body(torch.cat([obs, action, latent], dim=-1)))
        obs_logits = out[..., : self.obs_size] + self.copy_gain * (2 * obs - 1)
        if self.local is not None:
            n, lead = C.N_PLANES * C.N_CELLS, obs.shape[:-1]
            planes = obs[..., :n].reshape(-1, C.N_PLANES, C.SIZE, C.SIZE)
            local = self.local(planes).reshape(*lead, n)
            obs_logits = torch.cat([obs_logits[..., :n] + local, obs_logits[..., n:]], dim=-1)
        return obs_logits, out[..., self.obs_size]


class NextLatentPredictor(nn.Module):
    """P: (s_t, a_t) through residual blocks, an LSTM, two linear layers -> latent logits.

    ``forward`` takes batch-first sequences ``[B, T, ...]`` and an optional LSTM state
    ``(h, c)`` (each ``[1, B, hidden]``; None = zeros, a trial start).
    """

    def __init__(
        self, obs_size: int = C.BINARY_SIZE, n_actions: int = C.N_ACTIONS, hidden: int = 500, latent_bits: int = 12
    ):
        super().__init__()
        self.body = residual_stack(obs_size + n_actions, hidden)
        self.lstm = nn.LSTM(hidden, hidden, batch_first=True)
        self.head = nn.Sequential(nn.Linear(hidden, hidden), nn.ReLU(), nn.Linear(hidden, 2**latent_bits))

    def forward(self, obs, action, state=None):
        features, state = self.lstm(self.body(torch.cat([obs, action], dim=-1)), state)
        return self.head(features), state


class WorldModel(nn.Module):
    """E, D and P together, built from the sizes of ``conf/worldmodel`` (``sizes`` gives them back)."""

    def __init__(
        self,
        hidden_autoencoder: int = 800,
        hidden_predictor: int = 500,
        latent_bits: int = 12,
        obs_size: int = C.BINARY_SIZE,
        n_actions: int = C.N_ACTIONS,
        decoder_kernel: int = 0,
    ):
        super().__init__()
        self.sizes = dict(
            hidden_autoencoder=hidden_autoencoder,
            hidden_predictor=hidden_predictor,
            latent_bits=latent_bits,
            obs_size=obs_size,
            n_actions=n_actions,
            decoder_kernel=decoder_kernel,
        )
        shape = dict(obs_size=obs_size, n_actions=n_actions, latent_bits=latent_bits)
        self.encoder = TransitionEncoder(hidden=hidden_autoencoder, **shape)
        self.decoder = Decoder(hidden=hidden_autoencoder, kernel=decoder_kernel, **shape)
        self.predictor = NextLatentPredictor(hidden=hidden_predictor, **shape)

    @property
    def latent_bits(self) -> int:
        return self.sizes["latent_bits"]

    @property
    def n_actions(self) -> int:
        return self.sizes["n_actions"]

    def one_hot(self, action: torch.Tensor) -> torch.Tensor:
        """Action indices -> float one-hot."""
        return nn.functional.one_hot(action.long(), self.n_actions).float()

    def autoencode(self, obs, action, reward, next_obs):
        """D(s, a, E(s, a, r, s')) -> (obs logits, reward, latent); ``action`` as indices."""
        action = self.one_hot(action)
        latent = self.encoder(obs, action, reward, next_obs)
        obs_logits, reward_hat = self.decoder(obs, action, latent)
        return obs_logits, reward_hat, latent

    @torch.no_grad()
    def latent_index(self, obs, action, reward, next_obs) -> torch.Tensor:
        """The integer latent E gives a true transition: P's training target."""
        return bits_to_index(self.encoder(obs, self.one_hot(action), reward, next_obs))

    @torch.no_grad()
    def decode_logits(self, obs, action, index):
        """D(s, a, bits(index)) -> (next-observation logits, reward clamped to [-10, 10])."""
        obs_logits, reward = self.decoder(obs, self.one_hot(action), index_to_bits(index, self.latent_bits))
        return obs_logits, reward.clamp(-10.0, 10.0)

    def decode_index(self, obs, action, index):
        """D(s, a, bits(index)) -> (obs binarised at 0.5, reward clamped to [-10, 10])."""
        obs_logits, reward = self.decode_logits(obs, action, index)
        return (obs_logits > 0).float(), reward

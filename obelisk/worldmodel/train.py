"""Training and evaluating the world model: E and D first, then P on E's latents.

Losses (paper, appendix "World model"): E/D minimise the mean squared error of
``sigmoid(obs logits)`` against the true next binary obs (mean over bits) plus
``reward_weight`` times the reward's squared error (default 1: "MSE on both", each its own
mean). ``obs_loss="bce"`` (not in the paper; ``a4d988f``) puts the bits' binary cross-entropy
in place of their squared error: under MSE a bit D puts near 0 (a cell next to a mob, on
which D's copy gain starts at sigmoid(-5)) gets almost no gradient. P minimises the
cross-entropy of its logits against the integer latent E gives the true transition
(``bits_to_index``), over whole trials with its LSTM state zeroed at each trial start. E is
frozen while P trains.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import Task
>>> from obelisk.worldmodel.data import collect_transitions
>>> env = GridWorldEnv([Task.from_ascii("@.C.T....\\n" + ".........\\n" * 8)], replicas=4, max_steps=5)
>>> data = collect_transitions(env, None, 8, withheld=None)
>>> model = WorldModel(16, 16, latent_bits=4)
>>> _ = train_autoencoder(model, data, steps=2, lr=1e-3, batch_size=8)
>>> _ = train_predictor(model, data, steps=2, lr=1e-3, batch_size=2)
>>> sorted(evaluate_worldmodel(model, data))[:3]
['baseline_copy_bit_error_rate', 'bit_error_rate', 'exact_match']
"""

import math
from collections.abc import Callable

import torch
from torch.nn import functional as F
from tqdm import tqdm

from obelisk.env import cells as C
from obelisk.worldmodel.binarise import grid, neighbour_weights, plane
from obelisk.worldmodel.data import TrialData
from obelisk.worldmodel.nets import WorldModel, bits_to_index

LogFn = Callable[[int, dict], None]


def _device(model: torch.nn.Module) -> torch.device:
    return next(model.parameters()).device


def _steps(steps: int, progress, desc: str):
    """``1..steps``, through the progress bar factory when one is given."""
    return range(1, steps + 1) if progress is None else progress(range(1, steps + 1), desc=desc, unit="step")


def _check_finite(step: int, stage: str, **values: torch.Tensor) -> None:
    """Stop on a diverged loss or gradient norm: the world model is written only after training, so
    nothing is. Called at the logged steps and the last (each check waits for a GPU), which a nan,
    once in the weights, reaches."""
    for name, value in values.items():
        if not torch.isfinite(value):
            raise FloatingPointError(
                f"world model {stage}: {name} is {float(value)} at step {step}; stopped, "
                "no world model written (lower worldmodel.*.lr)"
            )


def autoencoder_loss(
    model: WorldModel, obs, action, reward, next_obs, reward_weight: float = 1.0, obs_loss: str = "mse"
):
    """``(loss, {"obs_mse", "reward_mse"})`` of D(s, a, E(s, a, r, s')) on a batch (see top); the parts
    are detached 0-dim tensors, read only when logged (``.item()`` at every step would wait for a GPU)."""
    obs_logits, reward_hat, _ = model.autoencode(obs, action, reward, next_obs)
    obs_mse = F.mse_loss(torch.sigmoid(obs_logits), next_obs)
    fit = obs_mse if obs_loss == "mse" else F.binary_cross_entropy_with_logits(obs_logits, next_obs)
    reward_mse = F.mse_loss(reward_hat, reward)
    return fit + reward_weight * reward_mse, {"obs_mse": obs_mse.detach(), "reward_mse": reward_mse.detach()}


def train_autoencoder(
    model: WorldModel,
    data: TrialData,
    steps: int,
    lr: float,
    batch_size: int,
    reward_weight: float = 1.0,
    seed: int = 0,
    log_every: int = 0,
    log: LogFn | None = None,
    progress: Callable[..., tqdm] | None = None,
    obs_loss: str = "mse",
) -> list[dict]:
    """Adam on E and D over uniformly drawn transitions. Returns the logged losses.

    ``progress``: a tqdm-like factory (``obelisk.train.logging.progress_bar``) to show the steps.
    """
    device, steps_per_trial = _device(model), data.trial_steps
    params = [*model.encoder.parameters(), *model.decoder.parameters()]
    optimiser = torch.optim.Adam(params, lr=lr)
    generator = torch.Generator().manual_seed(seed)
    model.train()
    history = []
    for step in _steps(steps, progress, "world model E/D"):
        flat = torch.randint(data.n_transitions, (batch_size,), generator=generator)
        batch = data.transitions(flat // steps_per_trial, flat % steps_per_trial, device)
        loss, parts = autoencoder_loss(model, *batch, reward_weight=reward_weight, obs_loss=obs_loss)
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        optimiser.step()
        if step == steps or step % (log_every or 1) == 0:
            _check_finite(step, "E/D", loss=loss)
        if log_every and (step % log_every == 0 or step == steps):
            history.append({"step": step, "loss": loss.item(), **{k: v.item() for k, v in parts.items()}})
            if log is not None:
                log(step, history[-1])
    model.eval()
    return history


@torch.no_grad()
def latent_targets(model: WorldModel, data: TrialData, chunk_trials: int = 256) -> torch.Tensor:
    """E's integer latent of every transition, ``[n, L]`` int64 (P's targets), on the data's device.

    E runs in ``eval()`` mode (its batch norm's running statistics), as in the envs.
    """
    was_training = model.encoder.training
    model.encoder.eval()
    out = []
    for start in range(0, len(data), chunk_trials):
        obs, action, reward = data.trials(torch.arange(start, min(start + chunk_trials, len(data))), _device(model))
        out.append(model.latent_index(obs[:, :-1], action, reward, obs[:, 1:]).to(data.obs.device))
    model.encoder.train(was_training)
    return torch.cat(out)


def train_predictor(
    model: WorldModel,
    data: TrialData,
    steps: int,
    lr: float,
    batch_size: int,
    grad_clip: float = 1.0,
    seed: int = 0,
    log_every: int = 0,
    log: LogFn | None = None,
    targets: torch.Tensor | None = None,
    progress: Callable[..., tqdm] | None = None,
) -> list[dict]:
    """Adam on P alone, on ``batch_size`` whole trials a step, against E's latents."""
    device = _device(model)
    targets = latent_targets(model, data) if targets is None else targets
    optimiser = torch.optim.Adam(model.predictor.parameters(), lr=lr)
    generator = torch.Generator().manual_seed(seed)
    model.predictor.train()
    history = []
    for step in _steps(steps, progress, "world model P"):
        index = torch.randint(len(data), (batch_size,), generator=generator)
        obs, action, _ = data.trials(index, device)
        logits, _ = model.predictor(obs[:, :-1], model.one_hot(action))  # zero state: trial start
        loss = F.cross_entropy(logits.flatten(0, 1), targets[index].to(device).flatten())
        optimiser.zero_grad(set_to_none=True)
        loss.backward()
        norm = torch.nn.utils.clip_grad_norm_(model.predictor.parameters(), grad_clip)
        optimiser.step()
        if step == steps or step % (log_every or 1) == 0:
            _check_finite(step, "P", loss=loss, gradient_norm=norm)
        if log_every and (step % log_every == 0 or step == steps):
            history.append({"step": step, "cross_entropy": loss.item()})
            if log is not None:
                log(step, history[-1])
    model.predictor.eval()
    return history


def mob_bits(obs: torch.Tensor) -> float:
    """How many zombie, cow and angel bits binary observations hold, in all."""
    return sum(obs[..., (code - 1) * C.N_CELLS : code * C.N_CELLS].sum().item() for code in C.MOBS)


def mob_steps(obs: torch.Tensor, next_obs: torch.Tensor, next_probs: torch.Tensor) -> tuple[float, float]:
    """(cells a mob plane newly holds in ``next_obs``, D's ``next_probs`` on the cells next to each mob
    that its plane did not hold), in all: both count steps, not mobs that stay or their neighbours."""
    moved = mass = 0.0
    for code in C.MOBS:
        was, now = obs[..., plane(code)], next_obs[..., plane(code)]
        moved += (now * (1 - was)).sum().item()
        fresh = next_probs[..., plane(code)] * (1 - was)
        mass += (neighbour_weights(fresh)[..., 1:, :, :].sum(-3) * grid(was)).sum().item()
    return moved, mass


@torch.no_grad()
def _chunk_sums(model: WorldModel, obs, action, reward) -> dict:
    """Sums over one chunk of whole trials of every quantity ``evaluate_worldmodel`` averages."""
    s, s_next = obs[:, :-1], obs[:, 1:]
    obs_logits, reward_hat, latent = model.autoencode(s, action, reward, s_next)
    wrong = (obs_logits > 0).float() != s_next
    target = bits_to_index(latent)
    logits, _ = model.predictor(s, model.one_hot(action))
    top1 = logits.argmax(-1)
    predicted_obs, _ = model.decode_index(s, action, top1)
    moved, step_mass = mob_steps(s, s_next, torch.sigmoid(obs_logits))
    return {
        "mobs_before": mob_bits(s),
        "mobs_moved": moved,
        "mob_step_mass": step_mass,
        "bit_errors": wrong.sum().item(),
        "exact": (~wrong.any(-1)).sum().item(),
        "mobs_true": mob_bits(s_next),
        "mobs_decoded": mob_bits((obs_logits > 0).float()),
        "mobs_predicted": mob_bits(predicted_obs),
        "reward_abs": (reward_hat.clamp(-10.0, 10.0) - reward).abs().sum().item(),
        "copy_errors": (s != s_next).sum().item(),
        "ce": F.cross_entropy(logits.flatten(0, 1), target.flatten(), reduction="sum").item(),
        "top1": (top1 == target).sum().item(),
        "predicted_bit_errors": (predicted_obs != s_next).sum().item(),
        "latents": torch.unique(target),
    }


@torch.no_grad()
def evaluate_worldmodel(model: WorldModel, data: TrialData, chunk_trials: int = 256) -> dict:
    """Metrics on held-out trials (teacher-forced, one step ahead).

    bit_error_rate, exact_match (transitions with no wrong bit), reward_mae: of D(s, a,
    E(s, a, r, s')) binarised, against the truth; baseline_copy_bit_error_rate: predicting
    s' = s. predictor_cross_entropy (nats), predictor_top1, predictor_perplexity: P against E's
    latent; predicted_bit_error_rate: D with P's most likely latent. latents_used: distinct
    latents E gives the data. mobs_kept, predicted_mobs_kept: mob bits (zombies, cows, angels)
    in D's binarised output, with E's latent or P's most likely one, over those in the truth
    (mobs die only by a killer or an angel: well below 1 means imagined mobs vanish).
    mobs_moved: the share of mobs that step to another cell, in the truth; mob_step_mass: D's
    probability (E's latent) summed over the free cells next to a mob, per mob: near
    mobs_moved if D knows how mobs move, near 0 if it only copies them.
    """
    was_training = model.training
    model.eval()
    totals, latents = {}, []
    for start in range(0, len(data), chunk_trials):
        chunk = data.trials(torch.arange(start, min(start + chunk_trials, len(data))), _device(model))
        sums = _chunk_sums(model, *chunk)
        latents.append(sums.pop("latents"))
        for key, value in sums.items():
            totals[key] = totals.get(key, 0.0) + value
    n, bits = data.n_transitions, data.obs.shape[-1]
    model.train(was_training)
    ce = totals["ce"] / n
    return {
        "bit_error_rate": totals["bit_errors"] / (n * bits),
        "exact_match": totals["exact"] / n,
        "reward_mae": totals["reward_abs"] / n,
        "baseline_copy_bit_error_rate": totals["copy_errors"] / (n * bits),
        "predictor_cross_entropy": ce,
        "predictor_top1": totals["top1"] / n,
        "predictor_perplexity": math.exp(min(ce, 50.0)),
        "predicted_bit_error_rate": totals["predicted_bit_errors"] / (n * bits),
        "latents_used": int(torch.unique(torch.cat(latents)).numel()),
        "mobs_kept": totals["mobs_decoded"] / max(totals["mobs_true"], 1.0),
        "predicted_mobs_kept": totals["mobs_predicted"] / max(totals["mobs_true"], 1.0),
        "mobs_moved": totals["mobs_moved"] / max(totals["mobs_before"], 1.0),
        "mob_step_mass": totals["mob_step_mass"] / max(totals["mobs_before"], 1.0),
    }

"""The world model: nets, data, training and checkpoints (tiny sizes; its envs are in
``test_worldmodel_envs.py``)."""

import pytest
import torch

from obelisk.env import GridWorldEnv, WithheldTaskError
from obelisk.env import cells as C
from obelisk.tasks import Task, test_task
from obelisk.worldmodel import (
    WorldModel,
    bits_to_index,
    collect_transitions,
    evaluate_worldmodel,
    index_to_bits,
    load_worldmodel,
    save_worldmodel,
    train_autoencoder,
)
from obelisk.worldmodel.data import check_no_withheld
from obelisk.worldmodel.train import autoencoder_loss, mob_steps

from conftest import tiny_worldmodel as tiny_model

WITHHELD = ("zombie", "angel", "killer")
SMALL_MAP = """\
#########
#@..C...#
#.......#
#..T..P.#
#.......#
#....C..#
#.T.....#
#.......#
#########
"""

pytestmark = pytest.mark.usefixtures("one_thread")


def test_straight_through_gradient_reaches_the_encoder():
    model = tiny_model()
    s, s_next = torch.rand(5, 816).round(), torch.rand(5, 816).round()
    action, reward = torch.randint(9, (5,)), torch.randn(5)
    latent = model.encoder(s, model.one_hot(action), reward, s_next)
    assert set(latent.unique().tolist()) <= {0.0, 1.0}  # forward value is the binary l
    obs_logits, reward_hat, _ = model.autoencode(s, action, reward, s_next)
    (obs_logits.sum() + reward_hat.sum()).backward()
    grad = model.encoder.bottleneck.weight.grad
    assert grad is not None and grad.abs().sum() > 0


def test_latent_index_bits_round_trip():
    index = torch.arange(4096)
    bits = index_to_bits(index, 12)
    assert bits.shape == (4096, 12)
    assert torch.equal(bits_to_index(bits), index)
    assert bits[1].tolist() == [1.0] + [0.0] * 11  # unit 0 is the least significant bit


def test_collection_refuses_the_withheld_combination():
    env = GridWorldEnv([test_task()], replicas=2, max_steps=3)  # the test task: Z + A + X
    with pytest.raises(WithheldTaskError):
        collect_transitions(env, None, 2, withheld=WITHHELD)
    data = collect_transitions(env, None, 2, withheld=None)  # out-of-distribution evaluation
    assert data.obs.shape == (2, 4, 816)
    carried_killer_only = torch.zeros(1, 816)
    carried_killer_only[0, 810 + 3] = 1.0  # the killer, carried, still counts as present
    check_no_withheld(carried_killer_only, WITHHELD)


def test_autoencoder_training_reduces_the_bit_error_rate():
    env = GridWorldEnv([Task.from_ascii(SMALL_MAP)], replicas=32, max_steps=10, seed=0)
    torch.manual_seed(0)
    train, held_out = (collect_transitions(env, None, n, withheld=WITHHELD) for n in (64, 32))
    model = tiny_model()
    before = evaluate_worldmodel(model, held_out)
    train_autoencoder(model, train, steps=300, lr=3e-3, batch_size=64)
    after = evaluate_worldmodel(model, held_out)
    # D starts as a copy of s_t (nets.COPY_GAIN_INIT) and learns the changes on top of it.
    assert before["bit_error_rate"] == pytest.approx(before["baseline_copy_bit_error_rate"])
    mobs = lambda obs: sum(obs[..., (c - 1) * C.N_CELLS : c * C.N_CELLS].sum() for c in C.MOBS)  # noqa: E731
    copied = float(mobs(held_out.obs[:, :-1].float()) / mobs(held_out.obs[:, 1:].float()))
    assert before["mobs_kept"] == pytest.approx(copied)  # a copy keeps every mob (that lives)
    assert after["bit_error_rate"] < 0.85 * after["baseline_copy_bit_error_rate"]
    assert after["reward_mae"] < before["reward_mae"]


def test_checkpoint_round_trip_and_truncation(tmp_path):
    model = tiny_model()
    path = tmp_path / "wm.pt"
    save_worldmodel(str(path), model, {"note": "tiny"})
    loaded, meta = load_worldmodel(str(path), sizes=model.sizes)
    assert meta == {"note": "tiny"}
    for key, value in model.state_dict().items():
        assert torch.equal(value, loaded.state_dict()[key])
    with pytest.raises(ValueError, match="sizes do not match") as info:
        load_worldmodel(str(path), sizes={"hidden_autoencoder": 800})
    assert "\n" not in str(info.value) and str(path) in str(info.value)
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    with pytest.raises(ValueError, match="truncated or corrupt") as info:
        load_worldmodel(str(path))
    assert "\n" not in str(info.value) and str(path) in str(info.value)


def test_collection_with_a_policy_module_splits_trials():
    from tensordict.nn import TensorDictModule

    class AlwaysRight(torch.nn.Module):
        def forward(self, observation):
            return torch.nn.functional.one_hot(torch.full(observation.shape[:-1], 4), 9).bool()

    policy = TensorDictModule(AlwaysRight(), in_keys=["observation"], out_keys=["action"])
    env = GridWorldEnv([Task.from_ascii(SMALL_MAP)], replicas=3, max_steps=6)
    data = collect_transitions(env, policy, 5, withheld=WITHHELD, trial_steps=3)
    assert data.obs.shape == (10, 4, 816) and (data.action == 4).all()
    assert data.episode.tolist() == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4]
    assert data.trial.tolist() == [0, 1] * 5
    assert torch.equal(data.obs[0, -1], data.obs[1, 0])  # trial 1 goes on from trial 0


def test_training_steps_run_through_the_progress_bar():
    """The main job shows E/D's and P's steps with their rate and time left."""
    from obelisk.worldmodel import train_predictor

    env = GridWorldEnv([Task.from_ascii(SMALL_MAP)], replicas=4, max_steps=5, seed=0)
    data = collect_transitions(env, None, 8, withheld=WITHHELD)
    shown = []

    def bar(iterable, desc, unit):
        shown.append((desc, len(iterable)))
        return iterable

    model = tiny_model()
    train_autoencoder(model, data, steps=3, lr=1e-3, batch_size=8, progress=bar)
    train_predictor(model, data, steps=2, lr=1e-3, batch_size=2, progress=bar)
    assert shown == [("world model E/D", 3), ("world model P", 2)]


def test_each_collection_batch_plays_fresh_training_tasks(smoke_cfg):
    """The world model's data covers n_tasks new random tasks per env batch, not one set replayed."""
    from obelisk.agent import LSTMActorCritic
    from obelisk.train.worldmodel import agent_episodes

    cfg = smoke_cfg()
    probe = GridWorldEnv([test_task()])
    agent = LSTMActorCritic(probe.observation_spec, probe.action_spec, hidden_size=8)
    batch = cfg.worldmodel.data.batch
    data = agent_episodes(agent, cfg, 2 * batch, seed=5)
    assert data.episode.unique().tolist() == list(range(2 * batch))
    starts = data.obs[data.trial == 0, 0]
    first = {tuple(s.nonzero().flatten().tolist()) for s in starts[:batch]}
    second = {tuple(s.nonzero().flatten().tolist()) for s in starts[batch:]}
    assert len(first) == len(second) == cfg.worldmodel.data.n_tasks and not first & second


def test_the_free_run_diagnostic_counts_the_simulators_mobs_exactly():
    """scripts/worldmodel_diagnostics.py free-run on the shipped world model: the test task starts
    with 4 zombies, 1 cow, 8 angels and the agent, and the simulator never adds a mob."""
    import subprocess
    import sys

    from conftest import ROOT

    out = subprocess.run(
        [sys.executable, "scripts/worldmodel_diagnostics.py", "free-run", "--threads", "1"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    rows = [line.split() for line in out.splitlines()[1:]]
    assert [r[:2] for r in rows[:5]] == [["test", s] for s in ("1", "5", "10", "20", "30")]
    first = [float(v) for v in rows[0][2:]]
    assert first[1:4] == [1.0, 8.0, 1.0] and 3.5 <= first[0] <= 4.0
    sims = [[float(v) for v in r[2:6]] for r in rows[:5]]
    assert all(later[0] <= earlier[0] for earlier, later in zip(sims, sims[1:]))  # zombies only die


def test_the_decoders_local_kernel_starts_at_zero_and_trains():
    torch.manual_seed(0)
    plain, local = (
        WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4, decoder_kernel=k) for k in (0, 3)
    )
    local.load_state_dict(plain.state_dict(), strict=False)  # all but the convolution
    s, a, latent = (torch.rand(6, C.BINARY_SIZE) < 0.1).float(), torch.eye(9)[:6], torch.zeros(6, 4)
    assert torch.equal(local.decoder(s, a, latent)[0], plain.decoder(s, a, latent)[0])
    env = GridWorldEnv([Task.from_ascii(SMALL_MAP)], replicas=32, max_steps=10, seed=0)
    data = collect_transitions(env, None, 64, withheld=WITHHELD)
    train_autoencoder(local, data, steps=200, lr=3e-3, batch_size=64)
    after = evaluate_worldmodel(local, data)
    assert local.decoder.local.weight.abs().max() > 0.01  # the loss reaches the kernel
    assert after["bit_error_rate"] < 0.85 * after["baseline_copy_bit_error_rate"]
    assert after["mob_step_mass"] > 0.05  # some weight next to the mobs (about 0.83 of them move)


def test_mob_steps_counts_moves_and_ds_mass_next_to_each_mob():
    s, s_next, probs = torch.zeros(1, C.BINARY_SIZE), torch.zeros(1, C.BINARY_SIZE), torch.zeros(1, C.BINARY_SIZE)
    zombie = slice((C.ZOMBIE - 1) * C.N_CELLS, C.ZOMBIE * C.N_CELLS)
    s[0, zombie.start + 40] = s_next[0, zombie.start + 41] = 1.0  # one zombie steps right
    s[0, zombie.start + 39] = s_next[0, zombie.start + 39] = 1.0  # a second one stays on its left
    probs[0, zombie.start + 41], probs[0, zombie.start + 31], probs[0, zombie.start + 40] = 0.5, 0.25, 0.9
    probs[0, zombie.start + 39] = 0.8
    # Own cells (0.9, 0.8) are no step; 41 and 31 neighbour the first, 31's neighbours hold no zombie.
    assert mob_steps(s, s_next, probs) == (1.0, 0.75)


def test_a_checkpoint_from_before_the_kernel_loads_without_one_and_refuses_a_config_with_one(tmp_path):
    model, path = tiny_model(), tmp_path / "old.pt"
    save_worldmodel(str(path), model)
    payload = torch.load(path, weights_only=True)
    del payload["sizes"]["decoder_kernel"]  # as written before 3fc1563 (2026-12-18)
    torch.save(payload, path)
    assert load_worldmodel(str(path), sizes={"decoder_kernel": 0})[0].decoder.local is None
    with pytest.raises(ValueError, match="decoder_kernel=0 in the file but 3 in the config"):
        load_worldmodel(str(path), sizes={"decoder_kernel": 3})


def test_bce_gives_a_bit_d_puts_near_zero_the_gradient_mse_denies_it():
    model = tiny_model()
    s, a = torch.zeros(8, C.BINARY_SIZE), torch.zeros(8, dtype=torch.long)
    s_next = s.clone()
    s_next[:, 40] = 1.0  # a bit D's copy gain puts at sigmoid(-5) when it starts
    grads = {}
    for how in ("mse", "bce"):
        model.zero_grad()
        loss, parts = autoencoder_loss(model, s, a, torch.zeros(8), s_next, obs_loss=how)
        loss.backward()
        grads[how] = model.decoder.head.bias.grad[40].abs().item()
    assert grads["bce"] > 50 * grads["mse"]

"""The world model's binarisations: exact small cases, and ``counts`` keeping every character."""

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import test_task
from obelisk.worldmodel import WorldModel, WorldModelEnv
from obelisk.worldmodel.binarise import (
    binarise,
    keep_counts,
    neighbour_weights,
    plane,
    take_moves,
    threshold,
    top_cells,
)


def test_top_cells_keeps_the_highest_scores_and_breaks_ties_by_the_lowest_index():
    scores = torch.tensor([[0.1, 0.9, 0.5, 0.5, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0]])
    kept = top_cells(scores, torch.tensor([2, 1]))
    assert kept.tolist() == [[0.0, 1.0, 1.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0, 0.0]]


def test_counts_moves_a_hedged_zombie_to_ds_best_cell_and_leaves_other_planes_thresholded():
    prev = torch.zeros(1, C.BINARY_SIZE)
    prev[0, plane(C.ZOMBIE)][40] = 1.0
    prev[0, plane(C.STONE)][0] = 1.0
    logits = torch.full((1, C.BINARY_SIZE), -9.0)
    logits[0, plane(C.ZOMBIE)][[39, 41]] = torch.tensor([-1.0, -0.5])  # both below 0.5
    logits[0, plane(C.STONE)][0] = 3.0
    logits[0, plane(C.TREE)][5] = -0.1  # just below 0.5: off in both
    out = keep_counts(prev, logits)
    assert out[0, plane(C.ZOMBIE)].nonzero().flatten().tolist() == [41]
    assert torch.equal(out[0, plane(C.STONE)], prev[0, plane(C.STONE)])
    assert out[0, plane(C.TREE)].sum() == 0
    assert threshold(logits)[0, plane(C.ZOMBIE)].sum() == 0  # the paper's rule loses it


def test_counts_keeps_a_character_in_place_where_d_gives_no_cell_any_weight():
    prev = torch.zeros(1, C.BINARY_SIZE)
    prev[0, plane(C.AGENT)][77] = 1.0
    out = keep_counts(prev, torch.full((1, C.BINARY_SIZE), -30.0))
    assert out[0, plane(C.AGENT)].nonzero().flatten().tolist() == [77]


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_counts_never_changes_how_many_of_each_character_there_are(seed):
    gen = torch.Generator().manual_seed(seed)
    prev = (torch.rand(3, C.BINARY_SIZE, generator=gen) < 0.05).float()
    logits = torch.randn(3, C.BINARY_SIZE, generator=gen) * 3
    out = keep_counts(prev, logits)
    for code in C.CHARACTERS:
        assert torch.equal(out[:, plane(code)].sum(-1), prev[:, plane(code)].sum(-1))
    rest = slice(plane(C.STONE).start, C.BINARY_SIZE)
    assert torch.equal(out[:, rest], threshold(logits)[:, rest])


def test_neighbour_weights_read_each_steps_cell_and_zero_off_the_grid():
    probs = torch.arange(C.N_CELLS, dtype=torch.float32)[None] / 100
    weights = neighbour_weights(probs)[0]  # [5, 9, 9]: stay, up, down, left, right
    assert weights[:, 4, 4].tolist() == pytest.approx([0.40, 0.31, 0.49, 0.39, 0.41])
    assert weights[:, 0, 0].tolist() == pytest.approx([0.00, 0.00, 0.09, 0.00, 0.01])


def test_moves_steps_a_zombie_only_where_d_gives_weight_and_keeps_it_when_d_gives_none():
    prev = torch.zeros(2, C.BINARY_SIZE)
    prev[:, plane(C.ZOMBIE).start + 40] = 1.0
    logits = torch.full((2, C.BINARY_SIZE), -30.0)
    logits[0, plane(C.ZOMBIE).start + 49] = -1.0  # row 0: D's only weight is on the cell below
    landed = [take_moves(prev, logits, torch.Generator().manual_seed(s))[:, plane(C.ZOMBIE)] for s in range(5)]
    for out in landed:
        assert out[0].nonzero().flatten().tolist() == [49]
        assert out[1].nonzero().flatten().tolist() == [40]  # row 1: no weight anywhere, it stays


def test_moves_draws_each_step_in_proportion_to_ds_weights():
    prev = torch.zeros(4000, C.BINARY_SIZE)
    prev[:, plane(C.COW).start + 40] = 1.0
    logits = torch.full((4000, C.BINARY_SIZE), -30.0)
    logits[:, plane(C.COW).start + 39] = torch.logit(torch.tensor(0.3))
    logits[:, plane(C.COW).start + 41] = torch.logit(torch.tensor(0.1))
    out = take_moves(prev, logits, torch.Generator().manual_seed(0))[:, plane(C.COW)]
    assert out[:, 39].mean().item() == pytest.approx(0.75, abs=0.03)
    assert out[:, 41].mean().item() == pytest.approx(0.25, abs=0.03)


def test_moves_refuses_a_cell_wanted_by_two_or_not_empty_before_as_the_simulator_does():
    prev = torch.zeros(1, C.BINARY_SIZE)
    prev[0, plane(C.ZOMBIE).start + 39] = prev[0, plane(C.ANGEL).start + 41] = 1.0  # both want 40
    prev[0, plane(C.COW).start + 10] = prev[0, plane(C.STONE).start + 11] = 1.0  # the cow wants a stone's cell
    logits = torch.full((1, C.BINARY_SIZE), -30.0)
    for code, cell in ((C.ZOMBIE, 40), (C.ANGEL, 40), (C.COW, 11), (C.STONE, 11)):
        logits[0, plane(code).start + cell] = 0.0
    out = take_moves(prev, logits, torch.Generator().manual_seed(0))
    for code, cell in ((C.ZOMBIE, 39), (C.ANGEL, 41), (C.COW, 10)):
        assert out[0, plane(code)].nonzero().flatten().tolist() == [cell]


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_moves_keeps_every_character_and_each_lands_within_one_step(seed):
    gen = torch.Generator().manual_seed(seed)
    prev = (torch.rand(3, C.BINARY_SIZE, generator=gen) < 0.05).float()
    logits = torch.randn(3, C.BINARY_SIZE, generator=gen) * 3
    out = take_moves(prev, logits, gen)
    for code in C.CHARACTERS:
        was, now = prev[:, plane(code)], out[:, plane(code)]
        assert torch.equal(now.sum(-1), was.sum(-1))
        reachable = neighbour_weights(was).amax(-3).flatten(1) > 0
        assert not (now.bool() & ~reachable).any()
    rest = slice(plane(C.STONE).start, C.BINARY_SIZE)
    assert torch.equal(out[:, rest], threshold(logits)[:, rest])


def test_threshold_is_the_decoders_own_binarisation():
    torch.manual_seed(0)
    model = WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4)
    obs = (torch.rand(5, C.BINARY_SIZE) < 0.1).float()
    action, index = torch.arange(5), torch.tensor([0, 3, 7, 9, 15])
    logits, _ = model.decode_logits(obs, action, index)
    assert torch.equal(binarise("threshold", obs, logits), model.decode_index(obs, action, index)[0])


@pytest.mark.parametrize("how", ["counts", "moves"])
def test_counts_and_moves_keep_the_test_tasks_imagined_mobs_over_a_whole_trial(how):
    torch.manual_seed(0)
    sim = GridWorldEnv([test_task()], replicas=8, seed=0)
    env = WorldModelEnv(
        WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4), like=sim, seed=0, binarise=how
    )
    obs = env.rollout(30)["next", "binary_obs"]  # random actions, an untrained model
    start = sim.reset()["binary_obs"]
    for code in C.CHARACTERS:
        assert torch.equal(obs[:, :, plane(code)].sum(-1), start[:, None, plane(code)].sum(-1).expand(8, 30))


def test_moves_repeats_under_the_envs_seed_and_differs_under_another():
    sim = GridWorldEnv([test_task()], replicas=8, seed=0)
    model = WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4)

    def trial(seed):
        torch.manual_seed(0)  # the rollout's actions
        env = WorldModelEnv(model, like=sim, seed=seed, binarise="moves")
        return env.rollout(30)["next", "binary_obs"]

    assert torch.equal(trial(0), trial(0)) and not torch.equal(trial(0), trial(1))


def test_an_unknown_binarisation_is_refused_in_one_line():
    sim = GridWorldEnv([test_task()], replicas=2)
    with pytest.raises(ValueError, match=r"thinking.binarise='round' is unknown; choose one of threshold"):
        WorldModelEnv(WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4), like=sim, binarise="round")
    with pytest.raises(ValueError, match="thinking.binarise"):
        binarise("round", torch.zeros(1, C.BINARY_SIZE), torch.zeros(1, C.BINARY_SIZE))


def test_encoded_thinking_binarises_as_asked_and_keeps_the_true_states_characters_with_moves():
    from obelisk.worldmodel import EncodedEnv

    torch.manual_seed(0)
    model = WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4)
    start = GridWorldEnv([test_task()], replicas=4, seed=0).reset()["binary_obs"]
    shown = {
        how: EncodedEnv(GridWorldEnv([test_task()], replicas=4, seed=0), model, binarise=how).rollout(5)
        for how in ("threshold", "moves")
    }
    for code in C.CHARACTERS:
        counts = shown["moves"]["next", "binary_obs"][:, :, plane(code)].sum(-1)
        assert torch.equal(counts, start[:, None, plane(code)].sum(-1).expand(4, 5))
    assert not torch.equal(shown["threshold"]["next", "binary_obs"], shown["moves"]["next", "binary_obs"])
    with pytest.raises(ValueError, match="thinking.binarise='round' is unknown"):
        EncodedEnv(GridWorldEnv([test_task()], replicas=2), model, binarise="round")

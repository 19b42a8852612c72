"""The world model's binarisations: exact small cases, and ``counts`` keeping every character."""

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import test_task
from obelisk.worldmodel import WorldModel, WorldModelEnv
from obelisk.worldmodel.binarise import binarise, keep_counts, plane, threshold, top_cells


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


def test_threshold_is_the_decoders_own_binarisation():
    torch.manual_seed(0)
    model = WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4)
    obs = (torch.rand(5, C.BINARY_SIZE) < 0.1).float()
    action, index = torch.arange(5), torch.tensor([0, 3, 7, 9, 15])
    logits, _ = model.decode_logits(obs, action, index)
    assert torch.equal(binarise("threshold", obs, logits), model.decode_index(obs, action, index)[0])


def test_counts_keeps_the_test_tasks_imagined_mobs_over_a_whole_trial():
    torch.manual_seed(0)
    sim = GridWorldEnv([test_task()], replicas=8, seed=0)
    env = WorldModelEnv(WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4),
                        like=sim, seed=0, binarise="counts")
    obs = env.rollout(30)["next", "binary_obs"]  # random actions, an untrained model
    start = sim.reset()["binary_obs"]
    for code in C.CHARACTERS:
        assert torch.equal(obs[:, :, plane(code)].sum(-1), start[:, None, plane(code)].sum(-1).expand(8, 30))


def test_an_unknown_binarisation_is_refused_in_one_line():
    sim = GridWorldEnv([test_task()], replicas=2)
    with pytest.raises(ValueError, match=r"thinking.binarise='round' is unknown; choose one of threshold"):
        WorldModelEnv(WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=4), like=sim,
                      binarise="round")
    with pytest.raises(ValueError, match="thinking.binarise"):
        binarise("round", torch.zeros(1, C.BINARY_SIZE), torch.zeros(1, C.BINARY_SIZE))

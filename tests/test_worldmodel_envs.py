"""The world model's two imagined envs: specs equal to the simulator's, resets from a given
state, seeded draws, partial resets and the door state they report (tiny sizes)."""

import math

import pytest
import torch
from tensordict import TensorDict
from torchrl.envs.utils import check_env_specs

from obelisk.env import INIT_STATE, GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import test_task
from obelisk.worldmodel import EncodedEnv, WorldModelEnv

from conftest import tiny_worldmodel as tiny_model

pytestmark = pytest.mark.usefixtures("one_thread")


def test_worldmodel_env_specs_equal_the_simulators():
    sim = GridWorldEnv([test_task()], replicas=3)
    env = WorldModelEnv(tiny_model(), like=sim)
    check_env_specs(env)
    assert env.output_spec == sim.output_spec
    assert env.input_spec == sim.input_spec
    assert env.batch_locked and env.batch_size == sim.batch_size


def test_reset_with_init_state_gives_the_true_observation():
    sim = GridWorldEnv([test_task()], replicas=4, random_flip=True, seed=1)
    sim.reset()
    env = WorldModelEnv(tiny_model(), like=GridWorldEnv([test_task()], replicas=4))
    env.rollout(4)  # some imagined steps first: reset must forget them
    td = env.reset(TensorDict({INIT_STATE: sim.initial_state()}, batch_size=[4]))
    truth = sim.reset(TensorDict({INIT_STATE: sim.initial_state()}, batch_size=[4]))
    assert torch.equal(td["binary_obs"], truth["binary_obs"])
    assert torch.equal(td["observation"], truth["observation"])
    assert not env.angel_door_open().any() and env.has_angel_door().all()


def test_worldmodel_env_is_deterministic_under_seed():
    sim = GridWorldEnv([test_task()], replicas=4)
    model = tiny_model()
    actions = torch.nn.functional.one_hot(torch.randint(9, (6, 4)), 9).bool()

    def play(seed):
        env = WorldModelEnv(model, like=sim, seed=seed)
        env.reset()
        return torch.stack(
            [env.step(TensorDict({"action": a}, batch_size=[4]))["next", "observation"] for a in actions]
        )

    assert torch.equal(play(3), play(3))
    assert not torch.equal(play(3), play(4))


def test_sampled_bits_follow_ds_probabilities_under_the_envs_seed():
    sim = GridWorldEnv([test_task()], replicas=200)
    model = tiny_model()
    with torch.no_grad():  # D says p = 0.25 for every bit, whatever it is given
        model.decoder.head.weight.zero_()
        model.decoder.head.bias.fill_(-math.log(3.0))
        model.decoder.copy_gain.zero_()
    action = {"action": torch.nn.functional.one_hot(torch.zeros(200, dtype=torch.long), 9).bool()}

    def step(seed, how="sample"):
        env = WorldModelEnv(model, like=sim, seed=seed, binarise=how)
        env.reset()
        return env.step(TensorDict(action, batch_size=[200]))["next", "binary_obs"]

    assert step(0, how="threshold").sum() == 0  # thresholded at 0.5: every bit off
    bits = step(0)
    assert set(bits.unique().tolist()) == {0.0, 1.0}
    assert abs(bits.mean().item() - 0.25) < 0.01  # 163,200 draws
    assert torch.equal(bits, step(0)) and not torch.equal(bits, step(1))


def test_latents_are_drawn_at_ps_own_probabilities():
    """The paper's sampling: each latent index at P's probability (temperature 1)."""
    env = WorldModelEnv(tiny_model(), like=GridWorldEnv([test_task()], replicas=4000), seed=0)
    logits = torch.log(torch.tensor([0.5, 0.3, 0.2] + [0.0] * 13)).expand(4000, 16)
    shares = torch.bincount(env._draw_latent(logits), minlength=16)[:3] / 4000
    assert torch.allclose(shares, torch.tensor([0.5, 0.3, 0.2]), atol=0.03)


def test_encoded_env_passes_check_env_specs():
    sim = GridWorldEnv([test_task()], replicas=2)
    env = EncodedEnv(sim, tiny_model())
    check_env_specs(env)
    assert env.output_spec == sim.output_spec
    td = env.reset(TensorDict({INIT_STATE: sim.initial_state()}, batch_size=[2]))
    assert torch.equal(td["binary_obs"], sim.reset()["binary_obs"])


def test_imagined_door_state_reads_the_predicted_diggable_plane():
    sim = GridWorldEnv([test_task()], replicas=2)
    env = WorldModelEnv(tiny_model(), like=sim)
    start = sim.initial_state()
    door = start["doors"][0].nonzero()[0]
    start["grid"][0, door[0], door[1]] = 0  # env 0's door already dug
    env.reset(TensorDict({INIT_STATE: start}, batch_size=[2]))
    assert env.angel_door_open().tolist() == [True, False]


def test_partial_reset_keeps_the_other_envs():
    sim = GridWorldEnv([test_task()], replicas=2)
    env = WorldModelEnv(tiny_model(), like=sim, seed=0)
    td = env.rand_step(env.reset())
    mask = torch.tensor([[True], [False]])
    td = env.reset(TensorDict({INIT_STATE: sim.initial_state(), "_reset": mask}, batch_size=[2]))
    assert torch.equal(td["binary_obs"][0], sim.reset()["binary_obs"][0])
    time = env.rand_step(td)["next", "observation"][:, C.TIME_FRACTION] * env.max_steps
    assert time.round().tolist() == [1.0, 2.0]  # env 1 went on from its step 1


def test_encoded_env_can_show_the_simulators_reward():
    twin = GridWorldEnv([test_task()], replicas=4, seed=5)
    env = EncodedEnv(GridWorldEnv([test_task()], replicas=4, seed=5), tiny_model(), decoded_reward=False)
    env.reset(), twin.reset()
    for _ in range(5):
        action = torch.nn.functional.one_hot(torch.randint(9, (4,)), 9).bool()
        td = TensorDict({"action": action}, batch_size=[4])
        shown, truth = env.step(td.clone())["next"], twin.step(td.clone())["next"]
        assert torch.equal(shown["reward"], truth["reward"])
        assert torch.equal(shown["observation"][:, 816:], truth["observation"][:, 816:])
    assert torch.equal(env.world.grid, twin.world.grid)

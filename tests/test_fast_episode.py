"""The fast episode (``obelisk.fast_episode``) is ``play_episode``'s, bit for bit, and trains alike."""

import pytest
import torch
from torchrl.envs.utils import ExplorationType

from obelisk import fast_episode
from obelisk.agent import LSTMActorCritic
from obelisk.env import GridWorldEnv
from obelisk.episode import LOSS_KEYS, evaluate, play, thinking_env
from obelisk.schema import ProbesConfig, ThinkingConfig
from obelisk.tasks import test_task
from obelisk.imagination import simulator_like
from obelisk.thinking import ThinkingEnv
from obelisk.train.agent import AgentTrainer

KEYS = LOSS_KEYS + (("next", "true_reward"),)


def thinking(mode: str) -> ThinkingEnv:
    real = GridWorldEnv([test_task(), test_task().flip_lr()], replicas=3, seed=0, random_flip=True)
    if mode == "none":
        return ThinkingEnv(real, None, 0, trial_steps=30)
    rewards = {"zombie_killed_by_angel": -4.0} if mode == "shadow" else None
    return ThinkingEnv(
        real,
        simulator_like(real, seed=1, rewards=rewards),
        blank_imagination=mode in ("blank", "blind"),
        hide_imagined_rewards=mode == "blind",
        reveal_real_trial=mode != "unrevealed",
    )


def episodes(mode: str, agent, grad: bool = False):
    out = []
    for fast in (False, True):
        env = agent.wrap_env(thinking(mode))
        env.set_seed(3)
        torch.manual_seed(3)
        assert fast_episode.supports(env, agent, KEYS, ExplorationType.RANDOM)
        out.append(play(env, agent, env.base_env.total_steps, keep=KEYS, grad=grad, fast=fast))
    return out


@pytest.mark.parametrize("mode", ["simulator", "none", "blank", "blind", "shadow", "unrevealed"])
def test_the_fast_episode_is_play_episodes_bit_for_bit(mode):
    """Simulator thinking, none, the blank and blind controls, a shadow replaying other imagined
    rewards, and imagined trials shown as the real one."""
    env = thinking(mode)
    torch.manual_seed(0)
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=32, sparse_input=False)
    plain, fast = episodes(mode, agent)
    assert set(plain.keys(True, True)) == set(fast.keys(True, True)) == set(KEYS)
    for key in KEYS:
        assert plain[key].dtype == fast[key].dtype and torch.equal(plain[key], fast[key]), key
    assert plain["next", "trial_return"][:, -1].abs().sum() > 0  # something happened


def test_with_the_graph_kept_the_embeddings_backpropagate_alike():
    env = thinking("simulator")
    torch.manual_seed(0)
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=16, sparse_input=False)
    grads = []
    for episode in episodes("simulator", agent, grad=True):
        weights = torch.linspace(-1, 1, episode["embed"].numel()).view_as(episode["embed"])
        grads.append(torch.autograd.grad((episode["embed"] * weights).sum(), list(agent.lstm.parameters())))
    for plain, fast in zip(*grads):
        torch.testing.assert_close(plain, fast)


@pytest.mark.parametrize("gradient", ["recompute", "rollout"])
def test_a_training_episode_gives_the_same_gradients_and_metrics(smoke_cfg, tmp_path, gradient):
    runs = []
    for fast in (False, True):
        cfg = smoke_cfg(
            f"train.fast_rollout={str(fast).lower()}", f"agent.loss.gradient={gradient}", "agent.net.sparse_input=false"
        )
        trainer = AgentTrainer(cfg, str(tmp_path / "a.pt"))
        metrics = trainer.train_episode()
        runs.append(
            (
                metrics,
                [p.grad.clone() for p in trainer.agent.parameters()],
                [p.detach().clone() for p in trainer.agent.parameters()],
            )
        )
    (plain_metrics, plain_grads, plain_weights), (fast_metrics, fast_grads, fast_weights) = runs
    assert plain_metrics == pytest.approx(fast_metrics, rel=1e-6, abs=1e-7)
    for plain, fast in zip(plain_grads + plain_weights, fast_grads + fast_weights):
        torch.testing.assert_close(plain, fast)


def test_evaluation_gives_the_same_figures():
    """The test task's evaluation, whose outcome recorder watches every step."""
    torch.manual_seed(0)
    probe = GridWorldEnv([test_task()])
    agent = LSTMActorCritic(probe.observation_spec, probe.action_spec, hidden_size=16, sparse_input=False)
    run = dict(env_cfg={}, thinking=ThinkingConfig(mode="simulator"), n_envs=8, seed=5)
    assert evaluate(agent, **run, fast=False) == evaluate(agent, **run, fast=True)


def test_what_it_cannot_play_goes_to_play_episode():
    real = GridWorldEnv([test_task()], replicas=2, seed=0)
    agent = LSTMActorCritic(real.observation_spec, real.action_spec, hidden_size=8)
    simulator = agent.wrap_env(thinking_env(real, ThinkingConfig(mode="simulator"), seed=0))
    probed = thinking_env(real, ThinkingConfig(mode="simulator", probes=ProbesConfig(hide=["zombie"])), seed=0)
    assert fast_episode.supports(simulator, agent, LOSS_KEYS, ExplorationType.RANDOM)
    assert not fast_episode.supports(simulator, agent, LOSS_KEYS, ExplorationType.MODE)
    assert not fast_episode.supports(agent.wrap_env(probed), agent, LOSS_KEYS, ExplorationType.RANDOM)
    assert not fast_episode.supports(simulator, agent, ("lstm_input",), ExplorationType.RANDOM)


def test_an_egocentric_agent_plays_alike():
    """The view is applied to each step's input as the agent's policy applies it."""
    env = thinking("simulator")
    torch.manual_seed(0)
    agent = LSTMActorCritic(
        env.observation_spec, env.action_spec, hidden_size=16, egocentric_radius=3, sparse_input=False
    )
    plain, fast = episodes("simulator", agent)
    for key in KEYS:
        assert torch.equal(plain[key], fast[key]), key
    # The sparse pass over whole episodes reads the view too: it gives the rollout's embeddings.
    agent.sparse_input = True
    replayed = agent.embed_episodes(fast.select("observation", "is_init").clone())
    torch.testing.assert_close(replayed["embed"], fast["embed"])

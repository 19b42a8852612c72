"""The A2C loss as the trainer runs it: the advantage carries no graph, per-task advantages, the
critic's share of the LSTM's gradient, and the two imagined-trial options (``imagined_reward_coeff``,
``imagined_entropy_scale``)."""

import os
import sys

import pytest
import torch

from obelisk.train.agent import AgentTrainer
from obelisk.train.loss import reduce_losses

from conftest import ROOT


def test_the_policy_loss_does_not_backpropagate_through_the_advantage(smoke_cfg, tmp_path):
    """The critic shares the LSTM: an advantage computed from the graph-carrying ``embed`` would let
    ``-(log_prob * advantage)`` train the LSTM through the value. The trainer's advantage has no
    graph, and the objective's gradient is exactly the score-function one."""
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    rollout = trainer._play(trainer.pool.tasks, 0, reuse=False)
    trainer.agent.embed_episodes(rollout)
    trainer._write_advantage(rollout)
    assert not rollout["advantage"].requires_grad and not rollout["value_target"].requires_grad
    lstm = list(trainer.agent.lstm.parameters())

    def lstm_gradient(loss):
        return torch.cat([g.flatten() for g in torch.autograd.grad(loss, lstm, retain_graph=True)])

    log_prob = trainer.agent.actor.get_dist(rollout).log_prob(rollout["action"])
    score_function = -(log_prob * rollout["advantage"].squeeze(-1)).mean()
    objective = trainer.loss(rollout)["loss_objective"]
    assert torch.allclose(lstm_gradient(objective), lstm_gradient(score_function), atol=1e-7)
    # What A2CLoss does left to itself: the advantage then carries the LSTM's graph.
    rollout.exclude("advantage", "value_target", inplace=True)
    trainer.loss.value_estimator(rollout)
    assert rollout["advantage"].requires_grad


def test_per_task_advantages_have_mean_0_and_sd_1_within_each_task(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg("agent.loss.per_task_advantage=true"), str(tmp_path / "a.pt"))
    rollout = trainer._play(trainer.pool.tasks, 0, reuse=False)
    trainer.agent.embed_episodes(rollout)
    trainer._write_advantage(rollout)
    by_task = rollout["advantage"].reshape(trainer.pool.n_tasks, -1)  # env i plays task i // replicas
    assert torch.allclose(by_task.mean(1), torch.zeros(trainer.pool.n_tasks), atol=1e-5)
    assert torch.allclose(by_task.std(1), torch.ones(trainer.pool.n_tasks), atol=1e-4)
    assert "train/loss_objective" in trainer.step()


def test_the_critic_share_of_the_lstm_gradient_scales_with_its_weight(smoke_cfg, tmp_path):
    """``scripts/gradient_shares.py``: the critic term's gradient is linear in ``critic_coeff`` and
    the policy's does not depend on it; both reach the shared LSTM."""
    sys.path.insert(0, os.path.join(ROOT, "scripts"))
    from gradient_shares import gradient_norms

    heavy = gradient_norms(AgentTrainer(smoke_cfg("agent.loss.critic_coeff=0.5"), str(tmp_path / "a.pt")))
    light = gradient_norms(AgentTrainer(smoke_cfg("agent.loss.critic_coeff=0.01"), str(tmp_path / "b.pt")))
    assert light["loss_critic"]["lstm"] == pytest.approx(heavy["loss_critic"]["lstm"] / 50, rel=1e-3)
    assert light["loss_objective"]["lstm"] == pytest.approx(heavy["loss_objective"]["lstm"], rel=1e-5)
    assert heavy["loss_objective"]["lstm"] > 0 and heavy["loss_critic"]["all"] > heavy["loss_critic"]["lstm"]


def test_imagined_reward_coeff_counts_the_imagined_trials_once_and_the_real_trial_unchanged(smoke_cfg, tmp_path):
    """``agent.loss.imagined_reward_coeff``: the loss's reward is the perceived reward times the
    coefficient in the imagined trials and the real reward, untouched, in the real one."""
    trainer = AgentTrainer(smoke_cfg("agent.loss.imagined_reward_coeff=0.25"), str(tmp_path / "i.pt"))
    rollout = trainer._play(trainer.pool.tasks, 0, reuse=False)
    loss_reward = trainer._loss_reward(rollout)
    thinking = slice(0, 3 * trainer.cfg.thinking.trial_steps)
    perceived = rollout["next", "perceived_reward"]
    assert perceived[:, thinking].abs().sum() > 0
    torch.testing.assert_close(loss_reward[:, thinking], 0.25 * perceived[:, thinking])
    real = slice(3 * trainer.cfg.thinking.trial_steps, None)
    torch.testing.assert_close(loss_reward[:, real], rollout["next", "reward"][:, real])
    plain = AgentTrainer(smoke_cfg(), str(tmp_path / "p.pt"))
    assert plain._loss_reward(rollout) is rollout["next", "reward"]


def test_imagined_entropy_scale_multiplies_the_imagined_trials_entropy_bonus_only(smoke_cfg, tmp_path):
    """``agent.loss.imagined_entropy_scale``: the entropy bonus of the imagined trials' steps is
    scaled, the real trial's and the other terms are the paper's."""
    plain = AgentTrainer(smoke_cfg(), str(tmp_path / "p.pt"))
    scaled = AgentTrainer(smoke_cfg("agent.loss.imagined_entropy_scale=3.0"), str(tmp_path / "s.pt"))
    before, after = plain.train_episode(), scaled.train_episode()  # the same weights and rollout
    assert after["train/loss_objective"] == pytest.approx(before["train/loss_objective"], rel=1e-5)
    assert after["train/loss_critic"] == pytest.approx(before["train/loss_critic"], rel=1e-5)
    rollout = scaled._play(scaled.pool.tasks_for(1), 0, reuse=False)
    scaled.agent.embed_episodes(rollout)
    scaled._write_advantage(rollout)
    per_step = scaled.loss(rollout)["loss_entropy"]  # [B, T], -entropy_coeff * entropy
    imagined = 3 * scaled.cfg.thinking.trial_steps
    assert per_step.shape == rollout.shape and imagined < per_step.shape[1]
    expected = (3.0 * per_step[:, :imagined].sum() + per_step[:, imagined:].sum()) / per_step.numel()
    reduced = reduce_losses(scaled.loss(rollout), imagined, 3.0)["loss_entropy"]
    torch.testing.assert_close(reduced, expected)
    assert float(reduced) < float(per_step.mean()) < 0  # a larger bonus, so a lower loss

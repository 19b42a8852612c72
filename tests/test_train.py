"""Agent training: one A2C step learns, bad losses stop cleanly, the advantage is what the loss
reads, run.py works. Checkpoints and resume: ``test_resume.py``."""

import os
import subprocess
import sys

import pytest
import torch

from obelisk.train.agent import AgentTrainer
from obelisk.train.loss import reduce_losses

from conftest import ROOT, run_py


def _weights(trainer):
    return {k: v.clone() for k, v in trainer.agent.state_dict().items()}


def test_a_training_step_changes_every_parameter(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    before = _weights(trainer)
    metrics = trainer.step()
    after = _weights(trainer)
    assert all(not torch.equal(before[k], after[k]) for k in before)
    assert {"train/trial1_reward", "train/trial4_reward", "train/loss_objective"} <= set(metrics)


def test_non_finite_loss_stops_and_keeps_the_last_checkpoint(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    trainer.step()
    trainer.save()
    saved = open(trainer.checkpoint_path, "rb").read()
    with torch.no_grad():
        trainer.agent.critic.module.weight.fill_(float("nan"))
    with pytest.raises(FloatingPointError, match="non-finite loss .* checkpoint .*a.pt is kept"):
        trainer.step()
    assert open(trainer.checkpoint_path, "rb").read() == saved


def test_run_py_shows_the_composed_config():
    out = run_py("--cfg", "job").stdout
    for group in ("env:", "agent:", "worldmodel:", "curriculum:", "thinking:", "logger:"):
        assert group in out


def test_main_job_end_to_end_on_the_smoke_preset(tmp_path):
    """``python run.py`` (stage=all, thinking=worldmodel): agent, world model, evaluation, figures."""
    import json

    out = run_py("preset=smoke", "logger=csv", f"hydra.run.dir={tmp_path}").stdout
    last = json.loads(out.strip().splitlines()[-1])
    assert [r["thinking"] for r in last["results"]] == ["worldmodel", "simulator", "encoded"]
    for name in ("agent.pt", "worldmodel.pt", "results.json", "results.md", "trials.png"):
        assert (tmp_path / name).exists(), name
    evaluated = run_py("stage=evaluate", "preset=smoke", "logger=none", "thinking=simulator",
                       f"eval.agent_checkpoint={tmp_path / 'agent.pt'}",
                       f"hydra.run.dir={tmp_path / 'eval'}").stdout
    result = json.loads(evaluated.strip().splitlines()[-1])
    assert {"thinking", "n_envs", "trial_reward", "door_open"} <= set(result)
    gain, se = result["real_minus_first"]
    assert se >= 0 and gain == pytest.approx(result["trial_reward"][-1] - result["trial_reward"][0],
                                             abs=1e-3)
    assert len(result["trial_reward"]) == 4 and result["n_envs"] == 16
    repeats = result["door_after_imagined"]  # every env is in exactly one of the two groups
    assert repeats["opened"][1] + repeats["not_opened"][1] == 16


def test_backprop_through_the_rollout_equals_rerunning_the_lstm(smoke_cfg, tmp_path):
    """Training reuses the rollout's graph; the gradient is the one a recurrent re-run gives."""
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    rollout = trainer._play(trainer.pool.tasks, seed=3, reuse=False, grad=True)
    replay = rollout.detach().clone()

    def gradient(td):
        trainer._write_advantage(td)
        losses = trainer.loss(td)
        total = losses["loss_objective"] + losses["loss_critic"] + losses["loss_entropy"]
        grads = torch.autograd.grad(total, list(trainer.agent.parameters()))
        return torch.cat([g.flatten() for g in grads])

    fast = gradient(trainer.agent.next_embed(rollout))
    rerun = gradient(trainer.agent.embed_episodes(replay))
    assert torch.allclose(fast, rerun, rtol=1e-4, atol=1e-6)


def test_recomputing_the_lstm_trains_like_backpropagating_through_the_rollout(smoke_cfg, tmp_path):
    """``agent.loss.gradient=recompute`` (no graph while playing, one fused LSTM pass after)."""
    weights = []
    for gradient in ("rollout", "recompute"):
        trainer = AgentTrainer(smoke_cfg(f"agent.loss.gradient={gradient}"), str(tmp_path / "a.pt"))
        before = _weights(trainer)
        trainer.step()
        weights.append(_weights(trainer))
    for key in before:
        assert not torch.equal(before[key], weights[1][key]), key
        assert torch.allclose(weights[0][key], weights[1][key], rtol=1e-4, atol=1e-5), key


def test_the_blank_baseline_scores_the_pool_by_what_thinking_is_worth(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg("curriculum.baseline=blank"), str(tmp_path / "b.pt"))
    for _ in range(smoke_cfg().curriculum.pretrain_episodes):  # pre-training: no scores yet
        trainer.step()
    assert torch.isnan(trainer.pool.scores).all()
    expected = trainer._score_tasks(trainer.pool.tasks, stream=3)  # before the event, same weights
    trainer.step()  # a generation event, then an episode
    event = trainer.pool.history[-1]
    assert event["removed_scores"] == sorted(expected.tolist())[:len(event["slots"])]
    metrics = trainer.evaluate()
    assert metrics["eval/thinking_value"] == pytest.approx(
        metrics["eval/trial4_reward"] - metrics["eval/blank_real_reward"])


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


def test_the_skill_probe_trains_then_scores_the_ten_starting_tasks(tmp_path):
    import json

    out = subprocess.run([sys.executable, "scripts/skill_probe.py", "--episodes", "2", "--envs", "20",
                          "--threads", "1", "--out", str(tmp_path), "preset=smoke", "thinking=none"],
                         cwd=ROOT, capture_output=True, text=True, timeout=300, check=True).stdout
    result = json.loads(out.strip().splitlines()[-1])
    assert result["episodes"] == 2 and len(result["rewards"]) == 10
    assert all(len(by_trial) == 1 and by_trial[-1] == result["rewards"][name]
               for name, by_trial in result["trials"].items())  # thinking=none: one trial
    assert result["rewards"]["dig_to_cows"] >= 0 and result["rewards"]["kill_zombies"] <= 0
    assert os.path.exists(tmp_path / "agent_training.pt")
    one = subprocess.run([sys.executable, "scripts/skill_probe.py", "--episodes", "1", "--envs", "20",
                          "--threads", "1", "--out", str(tmp_path / "one"), "--task", "kill_cows",
                          "preset=smoke", "thinking=none"],
                         cwd=ROOT, capture_output=True, text=True, timeout=300, check=True).stdout
    assert list(json.loads(one.strip().splitlines()[-1])["rewards"]) == ["kill_cows"]
    mirrored = subprocess.run([sys.executable, "scripts/skill_probe.py", "--episodes", "1", "--envs", "20",
                               "--threads", "1", "--out", str(tmp_path / "mirror"), "--task", "kill_cows",
                               "--mirror", "preset=smoke", "thinking=none"],
                              cwd=ROOT, capture_output=True, text=True, timeout=300, check=True).stdout
    assert list(json.loads(mirrored.strip().splitlines()[-1])["rewards"]) == ["kill_cows (mirrored)"]
    blank = subprocess.run([sys.executable, "scripts/skill_probe.py", "--agent", str(tmp_path / "agent_training.pt"),
                            "--blank", "--envs", "20", "--threads", "1", "--out", str(tmp_path / "blank"),
                            "preset=smoke", "thinking=simulator"],
                           cwd=ROOT, capture_output=True, text=True, timeout=300, check=True).stdout
    scored = json.loads(blank.strip().splitlines()[-1])
    assert scored["blank"] and all(len(by_trial) == 4 for by_trial in scored["trials"].values())
    bad = subprocess.run([sys.executable, "scripts/skill_probe.py", "--task", "dig_to_angels"],
                         cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert bad.returncode != 0 and "unknown or no task names ['dig_to_angels']" in bad.stderr.splitlines()[-1]


def test_the_warmup_plays_its_own_tasks_without_thinking_then_the_pool_with_it(smoke_cfg, tmp_path):
    """``curriculum.warmup_*``: the first episodes play the warm-up's tasks in one real trial and
    leave the pool's scores alone; then the pool's tasks come back, with three imagined trials."""
    cfg = smoke_cfg("curriculum.warmup_episodes=1", "curriculum.warmup_tasks=[dig_ahead]",
                    "curriculum.warmup_thinking=none")
    trainer = AgentTrainer(cfg, str(tmp_path / "w.pt"))
    warm = trainer.step()
    assert set(k for k in warm if "trial" in k) == {"train/warmup_trial1_reward"}
    assert {t.name for t in trainer._env_tasks[0]} == {"dig_ahead"} and trainer._env_tasks[1] == "none"
    assert torch.isnan(trainer.pool.scores).all()
    after = trainer.step()
    assert {"train/trial1_reward", "train/trial4_reward"} <= set(after)
    assert trainer._env_tasks[0] == trainer.pool.tasks and trainer._env_tasks[1] == "simulator"
    assert not torch.isnan(trainer.pool.scores).any()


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


@pytest.mark.parametrize("flip", [False, True])
def test_curriculum_random_flip_mirrors_some_training_envs_and_the_imagination_with_them(smoke_cfg, tmp_path, flip):
    """``curriculum.random_flip``: each env's start is its task or the task's mirror image, and
    the imagined trials start from the same map as the real one."""
    trainer = AgentTrainer(smoke_cfg(f"curriculum.random_flip={flip}"), str(tmp_path / "f.pt"))
    tasks = [t for t in trainer.pool.tasks_for(0)]
    env = trainer._thinking_env(tasks, seed=3).base_env
    env.reset()
    start = env.real.initial_state()["grid"]
    task_grid = torch.stack([t.grid() for t in tasks]).repeat_interleave(trainer.pool.replicas, 0)
    mirrored = (start != task_grid).flatten(1).any(1) & (start == task_grid.flip(-1)).flatten(1).all(1)
    assert bool(mirrored.any()) is flip
    assert ((start == task_grid).flatten(1).all(1) | mirrored).all()
    assert torch.equal(env.imagination.world.grid, start)


def test_training_time_evaluation_plays_validation_maps_only(smoke_cfg, tmp_path, monkeypatch):
    """Training never sees a test map: its evaluation plays every family's validation maps, no
    test-split map and never the paper's test task, and logs each family's solved share."""
    from obelisk.tasks import test_task
    from obelisk.tasks.families.suite import FAMILIES
    import obelisk.train.metrics as metrics_module

    played = []
    real_evaluate = metrics_module.evaluate
    monkeypatch.setattr(metrics_module, "evaluate",
                        lambda *a, **kw: played.extend(kw["task"]) or real_evaluate(*a, **kw))
    metrics = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt")).evaluate()
    rows = {t.rows for t in played}
    validation = {m.task.rows for f in FAMILIES.values() for m in f.split("validation")}
    test = {m.task.rows for f in FAMILIES.values() for m in f.split("test")} | {test_task().rows}
    assert rows and rows <= validation and not rows & test
    assert {f"eval/{name}_solved" for name in FAMILIES} <= set(metrics)

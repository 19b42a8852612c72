"""Agent training: one A2C step learns, bad losses stop cleanly, run.py works. The loss's terms:
``test_loss.py``; checkpoints and resume: ``test_resume.py``."""

import os
import subprocess
import sys

import pytest
import torch

from obelisk.train.agent import AgentTrainer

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


def test_a_pool_with_no_evolving_slot_skips_scoring_candidates_and_trains_the_same(smoke_cfg, tmp_path):
    cfg = smoke_cfg("curriculum.keep_starting=0", "curriculum.fresh_tasks=10", "curriculum.fresh_kind=orchard_twins")
    skipping, scoring = (AgentTrainer(cfg, str(tmp_path / f"{name}.pt")) for name in ("skip", "score"))

    def score_anyway():  # the full event: the candidates drawn and played, though no slot can take them
        scoring._score_tasks(scoring.pool.generate(), stream=1)
        return {}

    scoring.generation_event = score_anyway
    for _ in range(3):  # pre-training, then a generation event
        skipping.step(), scoring.step()
    assert skipping.pool.generated == scoring.pool.generated >= cfg.curriculum.n_tasks
    assert all(torch.equal(v, _weights(scoring)[k]) for k, v in _weights(skipping).items())
    assert skipping.generation_event() == {"curriculum/replaced": 0}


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
    evaluated = run_py(
        "stage=evaluate",
        "preset=smoke",
        "logger=none",
        "thinking=simulator",
        f"eval.agent_checkpoint={tmp_path / 'agent.pt'}",
        f"hydra.run.dir={tmp_path / 'eval'}",
    ).stdout
    result = json.loads(evaluated.strip().splitlines()[-1])
    assert {"thinking", "n_envs", "trial_reward", "door_open"} <= set(result)
    gain, se = result["real_minus_first"]
    assert se >= 0 and gain == pytest.approx(result["trial_reward"][-1] - result["trial_reward"][0], abs=1e-3)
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
    assert event["removed_scores"] == sorted(expected.tolist())[: len(event["slots"])]
    metrics = trainer.evaluate()
    assert metrics["eval/thinking_value"] == pytest.approx(
        metrics["eval/trial4_reward"] - metrics["eval/blank_real_reward"]
    )


def test_the_skill_probe_trains_then_scores_the_ten_starting_tasks(tmp_path):
    import json

    out = subprocess.run(
        [
            sys.executable,
            "scripts/skill_probe.py",
            "--episodes",
            "2",
            "--envs",
            "20",
            "--threads",
            "1",
            "--out",
            str(tmp_path),
            "preset=smoke",
            "thinking=none",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    result = json.loads(out.strip().splitlines()[-1])
    assert result["episodes"] == 2 and len(result["rewards"]) == 10
    assert all(
        len(by_trial) == 1 and by_trial[-1] == result["rewards"][name] for name, by_trial in result["trials"].items()
    )  # thinking=none: one trial
    assert result["rewards"]["dig_to_cows"] >= 0 and result["rewards"]["kill_zombies"] <= 0
    assert os.path.exists(tmp_path / "agent_training.pt")
    one = subprocess.run(
        [
            sys.executable,
            "scripts/skill_probe.py",
            "--episodes",
            "1",
            "--envs",
            "20",
            "--threads",
            "1",
            "--out",
            str(tmp_path / "one"),
            "--task",
            "kill_cows",
            "preset=smoke",
            "thinking=none",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    assert list(json.loads(one.strip().splitlines()[-1])["rewards"]) == ["kill_cows"]
    mirrored = subprocess.run(
        [
            sys.executable,
            "scripts/skill_probe.py",
            "--episodes",
            "1",
            "--envs",
            "20",
            "--threads",
            "1",
            "--out",
            str(tmp_path / "mirror"),
            "--task",
            "kill_cows",
            "--mirror",
            "preset=smoke",
            "thinking=none",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    assert list(json.loads(mirrored.strip().splitlines()[-1])["rewards"]) == ["kill_cows (mirrored)"]
    blank = subprocess.run(
        [
            sys.executable,
            "scripts/skill_probe.py",
            "--agent",
            str(tmp_path / "agent_training.pt"),
            "--blank",
            "--envs",
            "20",
            "--threads",
            "1",
            "--out",
            str(tmp_path / "blank"),
            "preset=smoke",
            "thinking=simulator",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout
    scored = json.loads(blank.strip().splitlines()[-1])
    assert scored["blank"] and all(len(by_trial) == 4 for by_trial in scored["trials"].values())
    bad = subprocess.run(
        [sys.executable, "scripts/skill_probe.py", "--task", "dig_to_angels"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert bad.returncode != 0 and "unknown or no task names ['dig_to_angels']" in bad.stderr.splitlines()[-1]


def test_the_warmup_plays_its_own_tasks_without_thinking_then_the_pool_with_it(smoke_cfg, tmp_path):
    """``curriculum.warmup_*``: the first episodes play the warm-up's tasks in one real trial and
    leave the pool's scores alone; then the pool's tasks come back, with three imagined trials."""
    cfg = smoke_cfg(
        "curriculum.warmup_episodes=1", "curriculum.warmup_tasks=[dig_ahead]", "curriculum.warmup_thinking=none"
    )
    trainer = AgentTrainer(cfg, str(tmp_path / "w.pt"))
    warm = trainer.step()
    assert set(k for k in warm if "trial" in k) == {"train/warmup_trial1_reward"}
    assert {t.name for t in trainer._env_tasks[0]} == {"dig_ahead"} and trainer._env_tasks[1] == "none"
    assert torch.isnan(trainer.pool.scores).all()
    after = trainer.step()
    assert {"train/trial1_reward", "train/trial4_reward"} <= set(after)
    assert trainer._env_tasks[0] == trainer.pool.tasks and trainer._env_tasks[1] == "simulator"
    assert not torch.isnan(trainer.pool.scores).any()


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
    monkeypatch.setattr(
        metrics_module, "evaluate", lambda *a, **kw: played.extend(kw["task"]) or real_evaluate(*a, **kw)
    )
    metrics = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt")).evaluate()
    rows = {t.rows for t in played}
    validation = {m.task.rows for f in FAMILIES.values() for m in f.split("validation")}
    test = {m.task.rows for f in FAMILIES.values() for m in f.split("test")} | {test_task().rows}
    assert rows and rows <= validation and not rows & test
    assert {f"eval/{name}_solved" for name in FAMILIES} <= set(metrics)


def test_each_training_episode_plays_new_fresh_tasks(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg("curriculum.fresh_tasks=2"), str(tmp_path / "a.pt"))
    trainer.step()
    first = [t.name for t in trainer._env_tasks[0]]  # what the env was built with
    trainer.step()
    second = [t.name for t in trainer._env_tasks[0]]  # what the env was built with
    assert first[:8] == second[:8] and first[8:] == ["fresh0", "fresh1"] and second[8:] == ["fresh2", "fresh3"]

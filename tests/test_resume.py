"""Checkpoints of agent training: resume is exact (in-process and after SIGKILL), a run counts from
its resumed episode, other sizes are refused, files written with the removed knobs still resume,
and ``train.init_agent`` and ``train.snapshot_every`` read and write agents."""

import io
import os
import signal
import subprocess
import sys
import time

import pytest
import torch

from obelisk.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from obelisk.train.agent import AgentTrainer

from conftest import ROOT, run_py
from wandb_records import finished_runs, offline_runs


def _weights(trainer):
    return {k: v.clone() for k, v in trainer.agent.state_dict().items()}


def test_resume_replays_an_uninterrupted_run_exactly(smoke_cfg, tmp_path):
    straight = AgentTrainer(smoke_cfg(), str(tmp_path / "straight.pt"))
    for _ in range(4):
        straight.step()
    first = AgentTrainer(smoke_cfg(), str(tmp_path / "split.pt"))
    for _ in range(2):
        first.step()
    first.save()
    resumed = AgentTrainer(smoke_cfg(), str(tmp_path / "split.pt"))
    resumed.load()
    assert resumed.episode == 2
    for _ in range(2):
        resumed.step()
    for key, value in _weights(straight).items():
        assert torch.equal(value, resumed.agent.state_dict()[key]), key
    assert [t.to_ascii() for t in straight.pool.tasks] == [t.to_ascii() for t in resumed.pool.tasks]


def test_a_resumed_run_counts_from_the_resumed_episode(smoke_cfg, tmp_path):
    from tqdm import tqdm

    from obelisk.train.agent import train_agent

    class NoLogger:
        def log(self, metrics, step):
            pass

        def commit(self):
            pass

    first = AgentTrainer(smoke_cfg(), str(tmp_path / "agent_training.pt"))
    first.step()
    first.save()
    logged = tmp_path / "csv" / "scalars" / "train" / "trial1_reward.csv"
    logged.parent.mkdir(parents=True)
    logged.write_text("1,-5.0\n2,-4.0\n")  # episode 2 was logged, then the run died before saving it
    cfg = smoke_cfg("resume=true", "train.episodes=3", "train.eval_every=100")
    with tqdm(total=3, file=io.StringIO()) as bar:
        trainer = train_agent(cfg, str(tmp_path), NoLogger(), progress=bar)
        # The ETA comes from (n - initial) / elapsed: resumed episodes must not count as new.
        assert (bar.initial, bar.n, trainer.episode) == (1, 3, 3)
    assert logged.read_text() == "1,-5.0\n"  # the resumed run logs episode 2 again, once


def test_checkpoint_of_another_architecture_is_refused(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    trainer.save()
    bigger = AgentTrainer(smoke_cfg("agent.net.hidden_size=32"), str(tmp_path / "a.pt"))
    with pytest.raises(CheckpointError, match="hidden_size=16, this run needs hidden_size=32"):
        bigger.load()


def test_sigkill_then_resume_equals_uninterrupted(tmp_path):
    """Killed after a checkpoint and resumed: the same weights as a run never killed, and one
    wandb run (offline, the default logger) holding every episode's row exactly once."""
    common = [
        "stage=train_agent",
        "preset=smoke",
        "thinking=simulator",
        "logger=wandb",
        "train.episodes=8",
        "train.checkpoint_every=2",
        "train.eval_every=100",
    ]
    run_py(*common, "logger.csv=false", f"hydra.run.dir={tmp_path / 'straight'}")
    killed_dir = tmp_path / "killed"
    env = {k: v for k, v in os.environ.items() if k != "WANDB_SERVICE"}  # a wandb service of its own
    env.update(OMP_NUM_THREADS="1", WANDB_SILENT="true")
    proc = subprocess.Popen(
        [sys.executable, os.path.join(ROOT, "run.py"), *common, f"hydra.run.dir={killed_dir}"],
        cwd=ROOT,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    checkpoint = killed_dir / "agent_training.pt"
    deadline = time.time() + 120
    while not checkpoint.exists() and time.time() < deadline and proc.poll() is None:
        time.sleep(0.05)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    episode = load_checkpoint(str(checkpoint), "agent_training")["episode"]
    assert episode < 8, "the run finished before it could be killed"
    (first_leg,) = offline_runs(str(killed_dir))  # what the killed run had logged: up to its checkpoint
    assert [row["train/step"] for row in first_leg["rows"]] == list(range(1, episode + 1))
    run_py(*common, f"hydra.run.dir={killed_dir}", "resume=true")
    straight = load_checkpoint(str(tmp_path / "straight" / "agent_training.pt"), "agent_training")
    resumed = load_checkpoint(str(checkpoint), "agent_training")
    assert resumed["episode"] == straight["episode"] == 8
    for key, value in straight["agent"].items():
        assert torch.equal(value, resumed["agent"][key]), key
    legs = finished_runs(str(killed_dir))
    assert len(legs) == 2 and {leg["id"] for leg in legs} == {(killed_dir / "wandb_run_id").read_text().strip()}
    assert sorted(row["train/step"] for leg in legs for row in leg["rows"]) == list(range(1, 9))
    assert (killed_dir / "csv" / "scalars" / "train" / "trial1_reward.csv").read_text().count("\n") == 8


def _old_style_checkpoint(trainer, path):
    """A training checkpoint as runs with the removed knobs wrote it (docs/findings.md, "Knobs removed
    from the schema"): a reward head optimised after the agent, a weight average, a mirror teacher."""
    head = torch.nn.Linear(trainer.agent.hidden_size, trainer.agent.n_actions)
    optim = torch.optim.Adam([*trainer.agent.parameters(), *head.parameters()], lr=1e-3)
    sum(p.sum() for p in optim.param_groups[0]["params"]).backward()
    optim.step()
    payload = {
        "episode": 1,
        "agent": trainer.agent.state_dict(),
        "optim": optim.state_dict(),
        "pool": trainer.pool.state_dict(),
        "advantage_norm": None,
        "reward_head": head.state_dict(),
        "average": {"agent": trainer.agent.state_dict(), "decay": 0.75, "updates": 1},
        "mirror_teacher": trainer.agent.state_dict(),
    }
    signature = {**trainer.signature(), "reward_prediction": True, "average_decay": 0.75, "mirror_teacher": "frozen"}
    save_checkpoint(path, payload, kind="agent_training", signature=signature, may_be_nan=("pool",))
    return optim


def test_a_checkpoint_with_removed_knobs_state_resumes_without_it(smoke_cfg, tmp_path):
    path = str(tmp_path / "old.pt")
    written = AgentTrainer(smoke_cfg(), path)
    optim = _old_style_checkpoint(written, path)
    resumed = AgentTrainer(smoke_cfg(), path)
    resumed.load()
    assert resumed.episode == 1
    for key, value in written.agent.state_dict().items():
        assert torch.equal(value, resumed.agent.state_dict()[key]), key
    n_agent = len(list(resumed.agent.parameters()))
    for i, param in enumerate(resumed.agent.parameters()):
        assert torch.equal(resumed.optim.state[param]["exp_avg"], optim.state_dict()["state"][i]["exp_avg"])
    assert len(resumed.optim.state_dict()["state"]) == n_agent
    assert "train/loss_objective" in resumed.step()
    resumed.save()
    assert set(load_checkpoint(path, "agent_training")) == {"episode", "agent", "optim", "pool", "config", "keep"}


def test_init_agent_starts_from_another_runs_weights_and_refuses_other_sizes(smoke_cfg, tmp_path):
    source = AgentTrainer(smoke_cfg(), str(tmp_path / "source.pt"))
    source.step()
    source.save()
    started = AgentTrainer(smoke_cfg(f"train.init_agent={tmp_path / 'source.pt'}"), str(tmp_path / "b.pt"))
    assert started.episode == 0
    for key, value in _weights(source).items():
        assert torch.equal(value, started.agent.state_dict()[key]), key
    with pytest.raises(CheckpointError, match=r"train.init_agent=.*source.pt holds an agent of .*'hidden_size'"):
        AgentTrainer(
            smoke_cfg(f"train.init_agent={tmp_path / 'source.pt'}", "agent.net.hidden_size=8"), str(tmp_path / "c.pt")
        )


def test_snapshot_every_writes_the_agent_at_those_episodes(smoke_cfg, tmp_path):
    from obelisk.train.agent import train_agent

    class NoLogger:
        def log(self, metrics, step):
            pass

        def commit(self):
            pass

    cfg = smoke_cfg("train.episodes=4", "train.snapshot_every=2")
    train_agent(cfg, str(tmp_path), NoLogger())
    written = sorted(p.name for p in tmp_path.glob("agent_*.pt"))
    assert written == ["agent_2.pt", "agent_4.pt", "agent_training.pt"]
    manifest = load_checkpoint(str(tmp_path / "agent_2.pt"), "agent")["manifest"]
    assert manifest["episodes"] == manifest["evaluated_at_episode"] == 2  # smoke: eval_every 2
    assert "eval/trial4_door_open" in manifest

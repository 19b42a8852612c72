"""Trust: a resume refuses surprises, non-finite values stop the run and never reach a checkpoint,
evaluations reach the logger, and the progress bars stay short."""

import io
import json
import os

import pytest
import torch
from omegaconf import OmegaConf
from tqdm import tqdm

from obelisk.checkpoint import load_checkpoint, safe_load, save_checkpoint
from obelisk.train.agent import AgentTrainer, train_agent
from obelisk.train.logging import RunLogger
from obelisk.train.resume import prepare
from obelisk.worldmodel.checkpoint import save_worldmodel
from obelisk.worldmodel.nets import WorldModel

from conftest import run_py
from wandb_records import finished_runs


def _first_leg(smoke_cfg, tmp_path):
    cfg = smoke_cfg("stage=train_agent")
    prepare(cfg)
    trainer = AgentTrainer(cfg, str(tmp_path / "agent_training.pt"))
    trainer.step()
    trainer.save()
    return trainer


def test_a_resume_with_other_settings_is_refused_unless_accepted_then_recorded(smoke_cfg, tmp_path):
    _first_leg(smoke_cfg, tmp_path)
    first = (tmp_path / "config_first.yaml").read_text()
    with pytest.raises(ValueError, match=r"agent\.optim\.lr 0\.001 -> 0\.01; set resume_accept_changes=true"):
        prepare(smoke_cfg("stage=train_agent", "resume=true", "agent.optim.lr=0.01"))
    prepare(smoke_cfg("stage=train_agent", "resume=true", "train.episodes=9"))  # where to stop is free
    with pytest.raises(ValueError, match="a resumed optimiser keeps its kind"):
        prepare(
            smoke_cfg(
                "stage=train_agent", "resume=true", "resume_accept_changes=true", "agent.optim._target_=torch.optim.SGD"
            )
        )
    with pytest.raises(ValueError, match="stage=evaluate has nothing to resume"):
        prepare(smoke_cfg("stage=evaluate", "resume=true"))
    accepted = smoke_cfg("stage=train_agent", "resume=true", "resume_accept_changes=true", "agent.optim.lr=0.01")
    prepare(accepted)
    resumes = json.loads((tmp_path / "resumes.json").read_text())
    assert resumes == [
        {"episode": 1, "changes": {}},
        {"episode": 1, "changes": {"agent.optim.lr": {"old": 0.001, "new": 0.01}}},
    ]
    assert (tmp_path / "config_first.yaml").read_text() == first  # the first run's settings, kept
    assert OmegaConf.load(tmp_path / "config_first.yaml").agent.optim.lr == 0.001
    resumed = AgentTrainer(accepted, str(tmp_path / "agent_training.pt"))
    resumed.load()
    assert [group["lr"] for group in resumed.optim.param_groups] == [0.01]  # the new settings' lr
    resumed.save()
    saved = load_checkpoint(str(tmp_path / "agent_training.pt"), "agent_training")
    assert saved["config"]["agent"]["optim"]["lr"] == 0.01  # the next resume compares with these


def test_a_setting_newer_than_the_checkpoint_resumes_at_its_default_only(smoke_cfg, tmp_path):
    trainer = _first_leg(smoke_cfg, tmp_path)
    path = str(tmp_path / "agent_training.pt")
    data = safe_load(path)
    del data["payload"]["config"]["thinking"]["reveal_real_trial"]  # as written before the option existed
    save_checkpoint(path, data["payload"], kind=data["kind"], signature=trainer.signature())
    prepare(smoke_cfg("stage=train_agent", "resume=true"))  # the default is how it ran then
    with pytest.raises(ValueError, match=r"thinking\.reveal_real_trial '\(absent\)' -> False"):
        prepare(smoke_cfg("stage=train_agent", "resume=true", "thinking.reveal_real_trial=false"))


def test_a_non_finite_gradient_stops_before_the_optimiser_steps(smoke_cfg, tmp_path, monkeypatch):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    before = {k: v.clone() for k, v in trainer.agent.state_dict().items()}
    monkeypatch.setattr(torch.nn.utils, "clip_grad_norm_", lambda *a, **k: torch.tensor(float("nan")))
    with pytest.raises(FloatingPointError, match=r"^non-finite gradient norm \(nan\) at episode 0; stopped"):
        trainer.step()
    assert all(torch.equal(v, trainer.agent.state_dict()[k]) for k, v in before.items())


def test_a_non_finite_rollout_stops(smoke_cfg, tmp_path, monkeypatch):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "a.pt"))
    play = trainer._play

    def diverged(*args, **kwargs):
        rollout = play(*args, **kwargs)
        rollout["next", "trial_return"] = torch.full_like(rollout["next", "trial_return"], float("inf"))
        return rollout

    monkeypatch.setattr(trainer, "_play", diverged)
    with pytest.raises(FloatingPointError, match="^non-finite trial returns in the rollout at episode 0"):
        trainer.step()


def test_nan_weights_are_never_written_over_a_good_checkpoint(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "agent_training.pt"))
    trainer.save()  # the pool's unscored tasks hold nan scores: those may be saved
    good = (tmp_path / "agent_training.pt").read_bytes()
    with torch.no_grad():
        trainer.agent.actor.module[0].module.weight[0, 0] = float("nan")
    with pytest.raises(FloatingPointError, match=r"^agent\.actor\..* holds inf or nan: not written to .*training"):
        trainer.save()
    assert (tmp_path / "agent_training.pt").read_bytes() == good
    model, wm_path = WorldModel(16, 16, latent_bits=4), str(tmp_path / "worldmodel.pt")
    save_worldmodel(wm_path, model)
    good = open(wm_path, "rb").read()
    with torch.no_grad():
        next(model.parameters()).fill_(float("inf"))
    with pytest.raises(FloatingPointError, match="^state_dict.* holds inf or nan"):
        save_worldmodel(wm_path, model)
    assert open(wm_path, "rb").read() == good


def test_world_model_training_at_lr_1e30_stops_and_keeps_the_world_model(smoke_cfg, tmp_path):
    from obelisk.train.worldmodel import train_worldmodel

    cfg = smoke_cfg("worldmodel.autoencoder.lr=1e30")
    agent = AgentTrainer(cfg, str(tmp_path / "a.pt")).agent
    path = tmp_path / cfg.worldmodel.checkpoint
    save_worldmodel(str(path), WorldModel(**cfg.worldmodel.sizes))
    good = path.read_bytes()
    logger = RunLogger({"backend": "none", "csv": False}, str(tmp_path), {}, "g", "run")
    with pytest.raises(FloatingPointError, match="^(world model E/D: loss is|state_dict).*"):
        train_worldmodel(cfg, agent, logger, str(tmp_path))
    assert path.read_bytes() == good


def test_a_diverging_agent_exits_2_in_one_line_and_keeps_its_last_checkpoint(tmp_path, monkeypatch):
    monkeypatch.setenv("TQDM_DISABLE", "1")
    result = run_py(
        "stage=train_agent",
        "preset=smoke",
        "thinking=simulator",
        "logger=csv",
        "agent.optim.lr=1e30",
        "train.checkpoint_every=1",
        f"hydra.run.dir={tmp_path}",
        check=False,
    )
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and lines[-1].startswith("error: non-finite loss"), result.stderr[-2000:]
    assert f"the last good checkpoint {tmp_path / 'agent_training.pt'} is kept" in lines[-1]
    assert load_checkpoint(str(tmp_path / "agent_training.pt"), "agent_training")["episode"] == 1


def test_an_evaluation_reaches_wandb_with_a_bar_a_summary_a_table_and_the_plot(smoke_cfg, tmp_path):
    from obelisk.evaluate import evaluate_stage

    cfg = smoke_cfg("logger=wandb", "eval.modes=[simulator,blank]")
    agent = AgentTrainer(cfg, str(tmp_path / "a.pt")).agent
    logger = RunLogger(OmegaConf.to_container(cfg.logger), str(tmp_path), {}, "g", "run")
    shown = io.StringIO()
    evaluate_stage(
        cfg,
        ["simulator", "blank"],
        agent=agent,
        logger=logger,
        progress=lambda **kw: tqdm(file=shown, mininterval=0, **kw),
    )
    logger.close()
    assert "evaluate: 100%" in shown.getvalue() and "2/2" in shown.getvalue()
    (run,) = finished_runs(str(tmp_path))
    (row,) = run["rows"]
    assert row["evaluate/trials"]["_type"] == "table-file" and row["evaluate/trials_png"]["_type"] == "image-file"
    assert os.path.isfile(tmp_path / "trials.png")
    results = json.loads((tmp_path / "results.json").read_text())["results"]
    assert run["summary"]["evaluate/simulator/trial4_reward"] == results[0]["trial_reward"][3]
    assert run["summary"]["evaluate/simulator+blank/trial1_reward"] == results[1]["trial_reward"][0]


def test_the_training_bar_shows_at_most_5_figures(smoke_cfg, tmp_path):
    class Held:
        def log(self, metrics, step):
            pass

        def commit(self):
            pass

    shown = io.StringIO()
    with tqdm(total=2, file=shown) as bar:
        train_agent(smoke_cfg("train.episodes=2", "train.eval_every=2"), str(tmp_path), Held(), progress=bar)
        assert 0 < len(bar.postfix.split(", ")) <= 5 and "eval t4" in bar.postfix


def test_an_evaluation_reaches_tensorboard_as_figures_a_table_and_the_plot(tmp_path):
    from matplotlib import pyplot
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    pyplot.imsave(tmp_path / "trials.png", torch.rand(20, 30, 3).numpy())
    logger = RunLogger({"backend": "tensorboard", "csv": True}, str(tmp_path), {}, "g", "run")
    logger.log_results(
        {"evaluate/simulator/trial4_reward": -3.5},
        ["thinking", "trial", "reward"],
        [["simulator", 4, -3.5]],
        image=str(tmp_path / "trials.png"),
    )
    logger.close()
    events = EventAccumulator(str(tmp_path / "tb" / "run"), size_guidance={"tensors": 0, "images": 0}).Reload()
    assert [e.value for e in events.Scalars("evaluate/simulator/trial4_reward")] == [-3.5]
    assert b"simulator | 4 | -3.5" in events.Tensors("evaluate/trials/text_summary")[0].tensor_proto.string_val[0]
    assert events.Images("evaluate/trials_png")[0].width == 30
    assert (tmp_path / "csv" / "scalars" / "evaluate" / "simulator" / "trial4_reward.csv").read_text() == "0,-3.5\n"

"""The paper's experiments as configs: each composes and validates; Table 2 runs as a sweep."""

import json

import pytest
from hydra import compose, initialize_config_dir

from obelisk.agent import save_agent
from obelisk.config import validate
from obelisk.train.agent import AgentTrainer

from conftest import CONF, run_py


@pytest.mark.parametrize("experiment", ["figure4", "figure5", "table2", "baselines"])
def test_experiment_configs_compose_and_validate(experiment, tmp_path):
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose("config", overrides=[f"experiment={experiment}", f"run_dir={tmp_path}"])
    validate(cfg)
    assert cfg.stage in ("train_agent", "evaluate")


def test_table2_sweep_runs_one_evaluation_per_reward(smoke_cfg, tmp_path):
    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "training.pt"))
    trainer.step()
    save_agent(str(tmp_path / "agent.pt"), trainer.agent, {"test": True})
    run_py(
        "-m",
        "experiment=table2",
        "preset=smoke",
        "logger=none",
        f"eval.agent_checkpoint={tmp_path / 'agent.pt'}",
        f"hydra.sweep.dir={tmp_path / 'sweep'}",
    )
    rewards = []
    for job in range(3):
        result = json.loads((tmp_path / "sweep" / str(job) / "results.json").read_text())
        assert result["thinking"] == "simulator" and len(result["door_open"]) == 4
        overrides = (tmp_path / "sweep" / str(job) / ".hydra" / "overrides.yaml").read_text()
        rewards.append(overrides.split("zombie_killed_by_angel=")[1].split()[0])
    assert sorted(rewards) == ["-4.0", "0.0", "2.0"]


def test_results_table_shows_the_thinking_gain_with_its_standard_error():
    from obelisk.evaluate import results_table

    row = {
        "thinking": "simulator",
        "trial_reward": [-3.0, -2.0, -1.0, 1.5],
        "door_open": [0.1, 0.2, 0.3, 0.4],
        "real_minus_first": [4.5, 0.25],
    }
    table = results_table([row])
    assert table.splitlines()[-1] == (
        "| simulator | -3.00 | -2.00 | -1.00 | 1.50 | 0.100 | 0.200 | 0.300 | 0.400 | +4.50 ± 0.25 |"
    )


def test_results_table_puts_a_single_trial_under_the_real_trial():
    from obelisk.evaluate import results_table

    four = {
        "thinking": "simulator",
        "trial_reward": [-3.0, -2.0, -1.0, 1.5],
        "door_open": [0.1, 0.2, 0.3, 0.4],
        "real_minus_first": [4.5, 0.25],
    }
    one = {"thinking": "none", "trial_reward": [-2.5], "door_open": [0.5], "real_minus_first": [0.0, 0.0]}
    assert results_table([four, one]).splitlines()[3] == (
        "| none | n/a | n/a | n/a | -2.50 | n/a | n/a | n/a | 0.500 | +0.00 ± 0.00 |"
    )


def test_results_table_says_whether_the_real_trial_repeats_an_imagined_door():
    from obelisk.evaluate import results_table

    row = {
        "thinking": "simulator",
        "trial_reward": [0.0] * 4,
        "door_open": [0.5, 0.0, 0.0, 0.25],
        "real_minus_first": [0.0, 0.0],
        "door_after_imagined": {"opened": [0.5, 2], "not_opened": [None, 0]},
    }
    assert "| simulator | 0.500 (2) | n/a (0) |" in results_table([row]).splitlines()


def test_results_table_shows_each_side_of_the_flipped_test_task():
    from obelisk.evaluate import results_table

    row = {
        "thinking": "simulator",
        "trial_reward": [0.0] * 2,
        "door_open": [0.5, 0.5],
        "real_minus_first": [0.0, 0.0],
        "door_by_side": {"as_drawn": [[1.0, 0.75], 4], "mirrored": [None, 0]},
    }
    assert "| simulator | 1.000 / 0.750 (4) | n/a (0) |" in results_table([row]).splitlines()


def test_evaluating_on_a_training_pool_plays_every_pool_task(smoke_cfg, tmp_path):
    from obelisk.evaluate import evaluate_stage

    trainer = AgentTrainer(smoke_cfg(), str(tmp_path / "training.pt"))
    trainer.step()
    trainer.save()  # writes curriculum.json beside the checkpoint
    save_agent(str(tmp_path / "agent.pt"), trainer.agent, {"test": True})
    pool_file = tmp_path / "curriculum.json"
    cfg = smoke_cfg(f"eval.pool_file={pool_file}", f"eval.agent_checkpoint={tmp_path / 'agent.pt'}", "eval.n_envs=20")
    validate(cfg)
    out = evaluate_stage(cfg, ["simulator", "blank", "decoy"])
    n_tasks = len(json.loads(pool_file.read_text())["tasks"])
    for result in out["results"]:
        assert result["n_envs"] == n_tasks * (20 // n_tasks)
        assert result["door_open"] is None and len(result["trial_reward"]) == 4
    assert [r["thinking"] for r in out["results"]] == ["simulator", "simulator+blank", "simulator+decoy"]
    assert len((tmp_path / "results.md").read_text().splitlines()) == 5

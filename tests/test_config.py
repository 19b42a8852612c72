"""Bad inputs fail at start in one line naming the input, and leave no half-written file;
the sweep launchers compose, and a real multirun gives one run directory per job."""

import json
import os

import pytest
import torch
from hydra.conf import HydraConf
from hydra.core.hydra_config import HydraConfig
from hydra.utils import instantiate
from omegaconf import OmegaConf

from obelisk import tasks
from obelisk.agent.checkpoint import load_agent
from obelisk.config import validate
from obelisk.errors import EXPECTED_ERRORS, one_line
from obelisk.curriculum import TaskPool
from obelisk.env import GridWorldEnv, WithheldTaskError
from obelisk.stages import _group_and_name
from obelisk.tasks.task import load_task_file
from obelisk.train.agent import AgentTrainer
from obelisk.checkpoint import CheckpointError
from obelisk.worldmodel.checkpoint import load_worldmodel, save_worldmodel
from obelisk.worldmodel.nets import WorldModel

from conftest import compose_config, run_py

SMOKE = ["preset=smoke", "logger=csv", "thinking=simulator"]
STAGES = "train_agent, train_worldmodel, evaluate, watch, all, benchmark"


def error_of(*overrides) -> str:
    """The one-line message that composing and validating ``overrides`` fails with."""
    try:
        validate(compose_config(*SMOKE, "run_dir=unused", *overrides))
    except EXPECTED_ERRORS as err:
        return one_line(err)
    raise AssertionError(f"{overrides} was accepted")


def _files(directory):
    return sorted(os.path.relpath(os.path.join(d, f), directory) for d, _, names in os.walk(directory) for f in names)


SHIPPED = [
    [],
    ["preset=cpu"],
    ["preset=paper"],
    ["preset=smoke"],
    ["curriculum=smoke"],
    ["worldmodel=small"],
    *([f"thinking={t}"] for t in ("blank", "blind", "encoded", "none", "simulator")),
    *([f"logger={b}"] for b in ("csv", "none", "tensorboard")),
    ["experiment=research/layout"],
]


@pytest.mark.parametrize("overrides", SHIPPED, ids=[" ".join(o) or "default" for o in SHIPPED])
def test_the_shipped_configs_validate(overrides):
    validate(compose_config("run_dir=unused", *overrides))


BAD = [  # (overrides, what the one-line message must say)
    (
        ["thinking=simulator", "thinking.probes.hide=[ghost]"],
        "thinking.probes.hide holds 'ghost', not a cell; choose from agent, angel, ",
    ),
    (
        ["thinking=dream"],
        "Could not find 'thinking/dream'; Available options in 'thinking': "
        "blank, blind, encoded, none, simulator, worldmodel",
    ),
    (["logger=kafka"], "Could not find 'logger/kafka'"),
    (["thinking.probes.plan=dance"], "thinking.probes.plan='dance' is unknown; choose one of None, angel_door"),
    (["eval.actions=greedy"], "eval.actions='greedy' is unknown; choose one of sample, mode"),
    (["train.keep=best"], "train.keep='best' is unknown; choose one of last, best_validation"),
    (
        ["thinking.binarise=round"],
        "thinking.binarise='round' is unknown; choose one of threshold, sample, counts, moves",
    ),
    (["worldmodel.autoencoder.obs_loss=l1"], "worldmodel.autoencoder.obs_loss='l1' is unknown; choose one of mse, bce"),
    (["worldmodel.sizes.decoder_kernel=2"], "worldmodel.sizes.decoder_kernel=2 is unknown; choose one of 0, 1, 3, 5"),
    (["thinking=worldmodel", "thinking.probes.plan=kill"], "thinking.probes need thinking.mode=simulator"),
    (["train.episodes=abc"], "train.episodes=abc: Value 'abc' of type 'str' could not be converted to Integer"),
    (["resume=maybe"], "resume=maybe: Value 'maybe' is not a valid bool"),
    (["agent.net.hiden_size=3"], "Could not override 'agent.net.hiden_size': Key 'hiden_size' not in 'NetConfig'"),
    (["curriculum.replicas=-1"], "curriculum.replicas=-1 must be >= 1"),
    (["curriculum.n_tasks=0"], "curriculum.n_tasks=0 must be >= 1"),
    (["curriculum.keep_starting=-1"], "curriculum.keep_starting=-1 must be >= 0"),
    (["curriculum.fresh_tasks=-1"], "curriculum.fresh_tasks=-1 must be >= 0"),
    (["curriculum.fresh_rooms=2"], "curriculum.fresh_rooms=2"),
    (["curriculum.room_curse_scale=2"], "curriculum.room_curse_scale=2.0 must be < 0"),
    (["train.episodes=0"], "train.episodes=0 must be >= 1"),
    (["eval.n_envs=-5"], "eval.n_envs=-5 must be >= 1"),
    (["logger.backend=kafka"], "logger.backend='kafka' is unknown; choose one of wandb, csv, tensorboard, none"),
    (["stage=trian_agent"], f"stage='trian_agent' is unknown; choose one of {STAGES}"),
    (["thinking.mode=dream"], "thinking.mode='dream' is unknown"),
    (["env.dynamics.zombie_chase_p=1.5"], "env.dynamics.zombie_chase_p=1.5 must be in [0, 1]"),
    (["curriculum.replace_fraction=-0.1"], "curriculum.replace_fraction=-0.1 must be in [0, 1]"),
    (["+thinking.rewards.fruitt=1"], "thinking.rewards.fruitt is not a reward"),
    (["device=gpu"], "device='gpu' is unknown"),
    (["worldmodel.sizes.hiden_predictor=3"], "Key 'hiden_predictor' not in 'WorldModelSizes'"),
    (["worldmodel.predictor.steps=0"], "worldmodel.predictor.steps=0 must be >= 1"),
    (
        ["worldmodel.autoencoder.lr=fast"],
        "worldmodel.autoencoder.lr=fast: Value 'fast' of type 'str' could not be converted to Float",
    ),
    (["worldmodel.sizes.latent_bits=24"], "worldmodel.sizes.latent_bits=24 must be in [1, 16]"),
    (["agent.net.egocentric_radius=9"], "agent.net.egocentric_radius=9 must be in [0, 8]"),
    (
        ["eval.modes=[simulator,decoy]"],
        "eval.modes holds 'decoy', which imagines another task of a pool; set eval.pool_file",
    ),
    (["curriculum.starting_tasks=[kill_cows,fly]"], "curriculum.starting_tasks: unknown or no task names ['fly']"),
    (["curriculum.warmup_tasks=[dig_ahead,dig]"], "curriculum.warmup_tasks: unknown or no task names ['dig']"),
    (
        ["curriculum.warmup_thinking=dream"],
        "curriculum.warmup_thinking='dream' is unknown; choose one of None, simulator, none",
    ),
    (["curriculum.warmup_episodes=-1"], "curriculum.warmup_episodes=-1 must be >= 0"),
    (
        ["curriculum.baseline=second_trial"],
        "curriculum.baseline='second_trial' is unknown; choose one of first_trial, blank",
    ),
]


@pytest.mark.parametrize("overrides, message", BAD, ids=[b[0][0] for b in BAD])
def test_a_bad_input_fails_at_start_in_one_line(overrides, message):
    line = error_of(*overrides)
    assert "\n" not in line
    assert message in line, line


def test_a_map_file_with_a_bad_symbol_names_file_row_and_column(tmp_path):
    rows = tasks.TEST_TASK_ASCII.splitlines()
    rows[2] = rows[2][:3] + "Q" + rows[2][4:]
    path = tmp_path / "bad.txt"
    path.write_text("\n".join(rows) + "\n")
    want = f"map '{path}': unknown symbol 'Q' at row 2, column 3"
    assert error_of(f"eval.task_file={path}") == want
    with pytest.raises(ValueError, match="cannot be read"):
        load_task_file(str(tmp_path / "missing.txt"))
    good = tmp_path / "good.txt"
    good.write_text(tasks.TEST_TASK_ASCII)
    assert load_task_file(str(good)).rows == tasks.test_task().rows


def test_a_bad_pool_file_fails_in_one_line_naming_it(tmp_path):
    missing = tmp_path / "missing.json"
    assert error_of(f"eval.pool_file={missing}").startswith(f"pool file '{missing}': cannot be read")
    wrong = tmp_path / "config.json"
    wrong.write_text('{"episode": 3}')
    assert error_of(f"eval.pool_file={wrong}") == f"pool file '{wrong}': not a curriculum.json (no 'tasks' map)"
    good = tmp_path / "curriculum.json"
    good.write_text('{"tasks": {"test": %s}}' % json.dumps(tasks.TEST_TASK_ASCII))
    a_map = tmp_path / "map.txt"
    a_map.write_text(tasks.TEST_TASK_ASCII)
    assert error_of(f"eval.pool_file={good}", f"eval.task_file={a_map}") == (
        "eval.task_file and eval.pool_file are both set; choose one"
    )


def test_a_withheld_task_is_refused_in_training():
    pool = TaskPool(n_tasks=2, replicas=1, pretrain_episodes=0)
    before = list(pool.tasks)
    with pytest.raises(WithheldTaskError) as err:
        pool.set_tasks([tasks.test_task(), tasks.test_task()])
    assert one_line(err.value) == (
        "task test contains the withheld combination zombie+angel+killer; training tasks must not"
    )
    assert pool.tasks == before


def test_a_checkpoint_of_another_architecture_is_refused(tmp_path):
    wm_path = str(tmp_path / "worldmodel.pt")
    save_worldmodel(wm_path, WorldModel(16, 16, latent_bits=4))
    saved = open(wm_path, "rb").read()
    probe = GridWorldEnv([tasks.test_task()])
    with pytest.raises(CheckpointError) as err:  # a world model where an agent is expected
        load_agent(wm_path, probe.observation_spec, probe.action_spec)
    assert one_line(err.value) == f"checkpoint {wm_path} is not an Obelisk checkpoint"
    agent_path = str(tmp_path / "agent_training.pt")
    AgentTrainer(compose_config(*SMOKE, f"run_dir={tmp_path}"), agent_path).save()
    with pytest.raises(ValueError, match=f"^{agent_path}: not a world-model checkpoint"):
        load_worldmodel(agent_path)
    assert open(wm_path, "rb").read() == saved


def _single_error_line(result) -> str:
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and len(lines) == 1, result.stderr
    assert lines[0].startswith("error: ")
    return lines[0]


def test_run_py_prints_one_line_and_exits_2(monkeypatch):
    line = _single_error_line(run_py("thinking=dream", check=False))
    assert "Could not find 'thinking/dream'" in line
    monkeypatch.setenv("HYDRA_FULL_ERROR", "1")
    full = run_py("thinking=dream", check=False)
    assert full.returncode == 1 and "Traceback (most recent call last)" in full.stderr


@pytest.mark.skipif(torch.cuda.is_available(), reason="this torch has CUDA")
def test_cuda_without_cuda_is_refused_in_one_line(tmp_path):
    from obelisk.device import resolve_device

    want = f"device='cuda' is not available: this torch ({torch.__version__}) has no CUDA"
    if torch.version.cuda is not None:  # a CUDA build on a machine without a GPU
        want = f"device='cuda' is not available: this torch ({torch.__version__}) sees 0 CUDA device(s)"
    assert error_of("device=cuda") == want
    with pytest.raises(ValueError, match="^device='cuda:1' is not available"):
        resolve_device("cuda:1")
    result = run_py("stage=train_agent", *SMOKE, "device=cuda", f"hydra.run.dir={tmp_path}", check=False)
    assert _single_error_line(result) == f"error: {want}"


def test_run_py_bad_value_leaves_no_checkpoint(tmp_path):
    run_dir = tmp_path / "run"
    result = run_py("stage=train_agent", *SMOKE, "curriculum.replicas=-1", f"hydra.run.dir={run_dir}", check=False)
    assert _single_error_line(result) == "error: curriculum.replicas=-1 must be >= 1"
    assert not [f for f in _files(run_dir) if f.endswith(".pt") or ".tmp-" in f]


def test_run_py_truncated_checkpoint_is_refused_and_kept(tmp_path, monkeypatch):
    monkeypatch.setenv("TQDM_DISABLE", "1")  # the stage has started: keep its progress bar off stderr
    run_dir = tmp_path / "run"
    path = run_dir / "agent_training.pt"
    AgentTrainer(compose_config(*SMOKE, f"run_dir={run_dir}"), str(path)).save()
    half = path.read_bytes()[: path.stat().st_size // 2]
    path.write_bytes(half)
    result = run_py("stage=train_agent", *SMOKE, f"hydra.run.dir={run_dir}", "resume=true", check=False)
    assert _single_error_line(result).startswith(f"error: checkpoint {path} is truncated or corrupt")
    assert path.read_bytes() == half
    assert not [f for f in _files(run_dir) if ".tmp-" in f or f == "agent.pt"]


def test_launcher_configscompose_config():
    joblib = compose_config("hydra/launcher=joblib", "hydra.launcher.n_jobs=2", hydra=True).hydra.launcher
    assert joblib._target_.endswith("JoblibLauncher") and joblib.n_jobs == 2
    slurm = compose_config(
        "hydra/launcher=submitit_slurm",
        "hydra.launcher.partition=gpu",
        "hydra.launcher.gpus_per_node=1",
        "hydra.launcher.timeout_min=720",
        hydra=True,
    ).hydra.launcher
    assert slurm._target_.endswith("SlurmLauncher")
    assert (slurm.partition, slurm.gpus_per_node, slurm.timeout_min) == ("gpu", 1, 720)
    for launcher in (joblib, slurm):
        instantiate(launcher)  # the plugin's class accepts its config (nothing is launched)


def test_multirun_gives_one_run_per_job_in_one_wandb_group(tmp_path):
    sweep = tmp_path / "sweep"
    run_py("-m", "stage=train_agent", *SMOKE, "train.episodes=1", "seed=0,1", f"hydra.sweep.dir={sweep}")
    for num in (0, 1):
        job_dir = sweep / str(num)
        assert (job_dir / "agent_training.pt").exists()
        assert f"seed={num}" in (job_dir / ".hydra" / "overrides.yaml").read_text()
        # The group each job computed: _group_and_name under that job's own Hydra config.
        saved = OmegaConf.load(job_dir / ".hydra" / "hydra.yaml")
        hydra_cfg = OmegaConf.structured(HydraConf)
        OmegaConf.set_struct(hydra_cfg, False)  # the saved file holds keys the schema lacks (env)
        hydra_cfg.merge_with(saved.hydra)
        try:
            HydraConfig.instance().set_config(OmegaConf.create({"hydra": hydra_cfg}))
            assert _group_and_name(str(job_dir)) == ("sweep", f"job{num}")
        finally:
            HydraConfig.instance().cfg = None
    assert torch.load(sweep / "0" / "agent_training.pt", weights_only=True)["payload"]["episode"] == 1

"""Device consistency without a GPU: an agent update, every imagination's steps and the world
model's training on a stand-in accelerator (``tests/accelerator.py``), where an op that mixes
devices fails as on CUDA; and the GPU check's message where no CUDA is."""

import os
import subprocess
import sys

import pytest
import torch
from torch.utils._python_dispatch import _disable_current_modes

from obelisk import tasks
from obelisk.agent.lstm import LSTMActorCritic
from obelisk.env import GridWorldEnv, randomness
from obelisk.episode import play_episode, thinking_env
from obelisk.research.planned import plan_tables
from obelisk.schema import ProbesConfig, ThinkingConfig
from obelisk.train.agent import AgentTrainer
from obelisk.worldmodel import TrialData, WorldModel, evaluate_worldmodel, train_autoencoder, train_predictor
from obelisk.choices import BINARISATIONS

from accelerator import DeviceMismatch, on_accelerator
from conftest import ROOT

SHORT = ["thinking.trial_steps=3", "thinking.n_thinking_trials=1", "train.eval_envs=4"]


@pytest.fixture
def accel(monkeypatch):
    with on_accelerator(monkeypatch) as device:
        yield device


def _on(device, *tensors):
    return all(t.device == device for t in tensors)


def test_the_stand_in_refuses_what_cuda_refuses(accel):
    x = torch.ones(3, device=accel)
    assert _on(accel, x * 2, x[torch.tensor([0, 2])], x + torch.tensor(1.0))  # CPU scalars and indices
    assert (x * 2).cpu().tolist() == [2.0, 2.0, 2.0]
    with pytest.raises(DeviceMismatch):
        x + torch.ones(3)
    with pytest.raises(DeviceMismatch):
        torch.rand(3, generator=torch.Generator(), device=accel)
    with pytest.raises(DeviceMismatch):  # a generator of the device, drawing on the CPU
        randomness.uniform((3,), randomness.make_generator(accel, 0), "cpu")


IMAGINATIONS = (
    ["none", "simulator", "blank", "planned"]
    + [f"worldmodel-{b}" for b in BINARISATIONS]
    + [f"encoded-{b}" for b in BINARISATIONS]
)


def _score_plans_outside(task, plan: str) -> None:
    """Score the plan's final cells before the check: a CPU computation, once per map, that takes
    minutes through the stand-in's dispatch."""
    with _disable_current_modes():
        for rows in (task.rows, [row[::-1] for row in task.rows]):  # as drawn and mirrored
            plan_tables(rows, plan)


def _thinking_env(real, imagination: str):
    mode, _, binarise = imagination.partition("-")
    if mode == "planned":
        _score_plans_outside(real.tasks[0], "angel_door")
    short = dict(n_thinking_trials=1, trial_steps=2)
    if mode in ("blank", "planned"):
        probes = ProbesConfig(plan="angel_door" if mode == "planned" else None)
        return thinking_env(real, ThinkingConfig(mode="simulator", blank=mode == "blank", probes=probes, **short), 0)
    model = WorldModel(16, 16, latent_bits=4, decoder_kernel=3) if binarise else None
    thinking = ThinkingConfig(mode=mode, binarise=binarise or "moves", **short)
    return thinking_env(real, thinking, 0, worldmodel=model)


@pytest.mark.parametrize("imagination", IMAGINATIONS)
def test_every_imagination_steps_on_the_device(accel, imagination):
    real = GridWorldEnv([tasks.test_task()], replicas=2, seed=0, device=accel, max_steps=2, random_flip=True)
    agent = LSTMActorCritic(real.observation_spec, real.action_spec, hidden_size=8).to(accel)
    env = agent.wrap_env(_thinking_env(real, imagination))
    episode = play_episode(env, agent.policy, env.base_env.total_steps)  # imagined trial, then the real one
    assert _on(accel, episode["observation"], episode["next", "trial_return"], episode["embed"])


# Every option of the update, and a generation event (blank baseline) before the first episode.
EVERY_OPTION = [
    "agent.loss.gradient=rollout",
    "curriculum.random_flip=true",
    "agent.loss.advantage=mc",
    "agent.loss.per_task_advantage=true",
    "agent.loss.imagined_reward_coeff=0.1",
    "agent.net.egocentric_radius=2",
    "curriculum.pretrain_episodes=0",
    "curriculum.baseline=blank",
]


@pytest.mark.parametrize("extras", [[], EVERY_OPTION], ids=["plain", "every_option"])
def test_an_agent_update_and_evaluation_on_the_device(accel, smoke_cfg, tmp_path, extras):
    trainer = AgentTrainer(smoke_cfg(f"device={accel.type}", *SHORT, *extras), str(tmp_path / "a.pt"))
    before = {k: v.clone() for k, v in trainer.agent.state_dict().items()}
    metrics = trainer.step()  # play, loss, backward, optimiser step
    metrics.update(trainer.evaluate())
    after = trainer.agent.state_dict()
    assert all(_on(accel, v) and not torch.equal(v.cpu(), before[k].cpu()) for k, v in after.items())
    assert {"train/loss_objective", "eval/trial2_reward", "eval/blank_real_reward"} <= set(metrics)


def _trial_data(n: int = 6, steps: int = 3) -> TrialData:
    """Random whole trials, on the CPU as ``collect_transitions`` keeps them."""
    generator = torch.Generator().manual_seed(0)
    obs = torch.rand(n, steps + 1, 816, generator=generator) < 0.05
    action = torch.randint(9, (n, steps), generator=generator)
    return TrialData(obs, action, torch.zeros(n, steps), torch.arange(n), torch.zeros(n, dtype=torch.long))


def test_a_worldmodel_training_step_on_the_device(accel):
    model = WorldModel(16, 16, latent_bits=4, decoder_kernel=3).to(accel)
    data = _trial_data()
    history = train_autoencoder(model, data, steps=2, lr=1e-3, batch_size=4, log_every=1, obs_loss="bce")
    history += train_predictor(model, data, steps=2, lr=1e-3, batch_size=2, log_every=1)
    metrics = evaluate_worldmodel(model, data)
    assert len(history) == 4 and 0 <= metrics["bit_error_rate"] <= 1
    assert all(_on(accel, p) for p in model.parameters())


def test_the_worldmodel_stage_trains_on_the_configured_device(accel, smoke_cfg, tmp_path):
    from obelisk.train.worldmodel import train_worldmodel

    class NoLogger:  # RunLogger's interface, logging nothing
        def log(self, metrics, step):
            pass

        def commit(self, flush=True):
            pass

    cfg = smoke_cfg(f"device={accel.type}", *SHORT, "worldmodel.autoencoder.steps=2", "worldmodel.predictor.steps=2")
    trainer = AgentTrainer(cfg, str(tmp_path / "a.pt"))  # its agent is on the device
    model, metrics = train_worldmodel(cfg, trainer.agent, NoLogger(), str(tmp_path))
    assert all(_on(accel, p) for p in model.parameters()) and "heldout/bit_error_rate" in metrics


@pytest.mark.skipif(torch.cuda.is_available(), reason="this torch has CUDA")
def test_the_gpu_check_stops_in_one_line_without_cuda():
    result = subprocess.run(
        [sys.executable, os.path.join(ROOT, "benchmarks", "gpu_check.py")],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=ROOT,
    )
    lines = result.stderr.strip().splitlines()
    assert result.returncode == 2 and result.stdout == "" and len(lines) == 1, result.stderr
    assert lines[0].startswith("error: benchmarks/gpu_check.py needs a GPU: device='cuda' is not available: ")

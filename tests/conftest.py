import os
import subprocess
import sys

import pytest
import torch
from hydra import compose, initialize_config_dir

import obelisk.schema  # noqa: F401  registers obelisk_schema, which conf/config.yaml names

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONF = os.path.join(ROOT, "conf")


@pytest.fixture
def one_thread():
    """Tiny matmuls gain nothing from threads, and on shared cores they lose a lot."""
    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    yield
    torch.set_num_threads(threads)


def tiny_worldmodel(bits: int = 4):
    """A seeded world model of tiny sizes."""
    from obelisk.worldmodel import WorldModel

    torch.manual_seed(0)
    return WorldModel(hidden_autoencoder=32, hidden_predictor=32, latent_bits=bits)


@pytest.fixture
def smoke_cfg(tmp_path):
    """Compose the smoke preset (no world model) with its run directory in tmp_path."""

    def make(*overrides):
        with initialize_config_dir(config_dir=CONF, version_base="1.3"):
            return compose(
                "config",
                overrides=["preset=smoke", "thinking=simulator", "logger=csv", f"run_dir={tmp_path}", *overrides],
            )

    return make


def compose_config(*overrides, hydra=False):
    """``conf/config.yaml`` composed with ``overrides`` (and the hydra node, if asked)."""
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose("config", overrides=list(overrides), return_hydra_config=hydra)


def run_py(*args, timeout=300, check=True):
    """Run ``python run.py`` in a subprocess; returns the CompletedProcess."""
    # Not WANDB_SERVICE: an in-process test's wandb service would outlive a killed run's stream.
    env = {k: v for k, v in os.environ.items() if k != "WANDB_SERVICE"}
    env.update(OMP_NUM_THREADS="1", WANDB_MODE="offline", WANDB_SILENT="true")
    result = subprocess.run(
        [sys.executable, os.path.join(ROOT, "run.py"), *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    if check and result.returncode != 0:
        raise AssertionError(f"run.py {' '.join(args)} failed:\n{result.stdout}\n{result.stderr[-3000:]}")
    return result

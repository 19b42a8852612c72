"""The local dashboard: TensorBoard, offline, over a smoke run's directory (``make dashboard``).

TensorBoard serves the run on a free port of this machine; its HTTP API gives back what the run
logged, and headless Chromium (``make test-browser``) shows the curve.
"""

import json
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request

import pytest

from obelisk.stages import run_stage

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _get(url: str, timeout: float = 60.0):
    """The JSON at ``url``, once TensorBoard has started and read the run (bounded in time)."""
    deadline = time.monotonic() + timeout
    while True:
        try:
            with urllib.request.urlopen(url, timeout=5) as response:
                data = json.load(response)
            if data:
                return data
        except (urllib.error.URLError, ConnectionError, json.JSONDecodeError):
            pass
        assert time.monotonic() < deadline, f"TensorBoard gave nothing at {url}"
        time.sleep(0.5)


@pytest.fixture(scope="module")
def dashboard(tmp_path_factory):
    """A smoke run logged to TensorBoard (an evaluation every episode, 6), served on a free port."""
    from hydra import compose, initialize_config_dir

    from conftest import CONF

    run_dir = tmp_path_factory.mktemp("run")
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config",
            overrides=[
                "stage=train_agent",
                "preset=smoke",
                "thinking=simulator",
                "logger=tensorboard",
                "logger.csv=false",
                "train.episodes=6",
                "train.eval_every=1",
                f"run_dir={run_dir}",
            ],
        )
    run_stage(cfg)
    port = _free_port()
    server = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tensorboard.main",
            "--logdir",
            str(run_dir),
            "--host",
            "127.0.0.1",
            "--port",
            str(port),
            "--load_fast=false",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        yield f"http://127.0.0.1:{port}", run_dir
    finally:
        server.terminate()
        server.wait(timeout=30)


def test_tensorboard_serves_the_evaluation_curve_of_a_smoke_run(dashboard):
    url, _ = dashboard
    runs = _get(f"{url}/data/runs")
    assert runs == ["tb/run"]
    points = _get(f"{url}/data/plugin/scalars/scalars?run=tb/run&tag=eval/trial4_reward")
    assert [step for _, step, _ in points] == [1, 2, 3, 4, 5, 6]


RUN_COLOUR = (1.0, 0.44, 0.26)  # the first run's line in TensorBoard's scalars dashboard (#ff7043)


@pytest.mark.browser
@pytest.mark.skipif(CHROMIUM is None, reason="Chromium is absent (make test-browser installs it)")
def test_headless_chromium_shows_the_curve(dashboard):
    """The scalars dashboard (lines drawn as SVG, which headless Chromium renders without a GPU),
    filtered to the curve; the window is the chart's height, so only its line has the run's colour."""
    import numpy as np
    from matplotlib import image

    url, run_dir = dashboard
    _get(f"{url}/data/plugin/scalars/scalars?run=tb/run&tag=eval/trial4_reward")
    shot = run_dir / "dashboard.png"
    subprocess.run(
        [
            CHROMIUM,
            "--headless=old",
            "--no-sandbox",
            "--window-size=1000,450",
            "--virtual-time-budget=30000",
            f"--screenshot={shot}",
            f"{url}/#scalars&tagFilter=eval%2Ftrial4_reward&_smoothingWeight=0",
        ],
        check=True,
        capture_output=True,
        timeout=120,
        env=dict(os.environ, HOME=str(run_dir)),
    )
    chart = image.imread(shot)[170:, 280:, :3]  # below the tag filter, right of the runs pane
    line = (np.abs(chart - np.array(RUN_COLOUR)) < 0.08).all(-1).sum()
    assert line > 300, f"{shot} shows no curve ({line} pixels of the run's colour)"

"""Bad inputs through ``run.py``: configs, maps, checkpoints, directories and devices.

Each one exits 2 with at most 3 lines of output naming the input, at validation or at the first
load, and leaves an existing run directory's checkpoints as they were. A booby-trapped checkpoint
(a pickle whose unpickling would create a file) is refused and its payload never runs. The runs
go two at a time, and most fail before torch is imported.
"""

import hashlib
from concurrent.futures import ThreadPoolExecutor

import pytest
import torch

from obelisk import tasks
from obelisk.agent.checkpoint import save_agent
from obelisk.checkpoint import save_checkpoint
from obelisk.train.agent import AgentTrainer
from obelisk.worldmodel.checkpoint import save_worldmodel
from obelisk.worldmodel.nets import WorldModel

from conftest import compose_config as _compose
from conftest import run_py
from test_config import SMOKE

BASE = ["preset=smoke", "logger=none", "thinking=simulator"]
EVAL, TRAIN = ["stage=evaluate", *BASE], ["stage=train_agent", *BASE]


class Trap:
    """Unpickling this runs ``open(marker, "w")``: a stand-in for any code a checkpoint could carry."""

    def __init__(self, marker: str):
        self.marker = marker

    def __reduce__(self):
        return open, (self.marker, "w")


def booby_trap(path, marker) -> str:
    """A file that looks like an Obelisk checkpoint and creates ``marker`` when loaded as a pickle."""
    torch.save(
        {"kind": "agent_training", "signature": {}, "payload": {"episode": 1, "agent": Trap(str(marker))}}, str(path)
    )
    return str(path)


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    """The bad files and an existing run directory (with checkpoints), named by what they are."""
    root = tmp_path_factory.mktemp("bad")
    run = root / "run"
    AgentTrainer(_compose(*SMOKE, f"run_dir={run}"), str(run / "agent_training.pt")).save()
    trainer = AgentTrainer(_compose(*SMOKE, f"run_dir={run}"), str(run / "unused.pt"))
    save_agent(str(run / "agent.pt"), trainer.agent, {})
    save_worldmodel(str(run / "worldmodel.pt"), WorldModel(16, 16, latent_bits=4))
    old = root / "old"  # a checkpoint from before checkpoints recorded their settings
    save_checkpoint(str(old / "agent_training.pt"), {"episode": 1}, kind="agent_training", signature={})
    trapped = root / "trapped"
    trapped.mkdir()
    files = {"run": run, "old": old, "trapped_dir": trapped, "root": root, "marker": root / "payload_ran"}
    files["trap"] = booby_trap(root / "trap.pt", files["marker"])
    booby_trap(trapped / "agent_training.pt", files["marker"])
    rows = tasks.TEST_TASK_ASCII.splitlines()
    for name, text in {
        "short_map.txt": "\n".join(rows[:8]),
        "not_json.json": "{tasks",
        "a_file": "not a directory",
    }.items():
        (root / name).write_text(text)
    (root / "binary.txt").write_bytes(bytes(range(256)) * 4)
    (root / "truncated.pt").write_bytes((run / "agent.pt").read_bytes()[:300])
    return files


def cases(f) -> list[tuple[str, list[str], str]]:
    """(id, arguments, what the one line must say): it names the key or the file."""
    r, run, trap = f["root"], f["run"], f["trap"]
    agent, wm = "eval.agent_checkpoint", "eval.worldmodel_checkpoint"
    good_agent = f"{agent}={run / 'agent.pt'}"
    cuda = [] if torch.cuda.is_available() else [("cuda", [*TRAIN, "device=cuda"], "device='cuda' is not available")]
    return cuda + [
        ("unknown group option", [*EVAL, "thinking=dream"], "Could not find 'thinking/dream'"),
        ("unknown key", [*EVAL, "agent.net.hiden_size=3"], "Key 'hiden_size' not in 'NetConfig'"),
        ("wrong type", [*TRAIN, "train.episodes=abc"], "train.episodes=abc"),
        ("bad bool", [*TRAIN, "resume=maybe"], "resume=maybe"),
        ("negative count", [*TRAIN, "curriculum.replicas=-1"], "curriculum.replicas=-1 must be >= 1"),
        (
            "float32 inf reward",
            [*TRAIN, "env.rewards.zombie_touch=1e39"],
            "env.rewards.zombie_touch=1e+39 is not a finite",
        ),
        ("inf lr", [*TRAIN, "agent.optim.lr=inf"], "agent.optim.lr=inf is not a finite float32"),
        ("lr beyond Adam's float32", [*TRAIN, "agent.optim.lr=1e38"], "agent.optim.lr=1e+38 is too large"),
        ("nan lr", [*TRAIN, "worldmodel.autoencoder.lr=nan"], "worldmodel.autoencoder.lr=nan is not a finite"),
        ("float32 inf grad clip", [*TRAIN, "worldmodel.predictor.grad_clip=1e40"], "worldmodel.predictor.grad_clip"),
        ("probability above 1", [*TRAIN, "env.dynamics.zombie_chase_p=1.5"], "env.dynamics.zombie_chase_p=1.5"),
        ("unknown stage", [*BASE, "stage=trian_agent"], "stage='trian_agent' is unknown"),
        ("unknown logger", [*TRAIN, "logger.backend=kafka"], "logger.backend='kafka' is unknown"),
        ("unknown device", [*TRAIN, "device=gpu"], "device='gpu' is unknown"),
        ("unknown eval mode", [*TRAIN, "eval.modes=[simulator,dream]"], "eval.modes holds 'dream'"),
        ("unknown task", [*TRAIN, "curriculum.starting_tasks=[fly]"], "curriculum.starting_tasks"),
        ("unknown reward", [*TRAIN, "+thinking.rewards.fruitt=1"], "thinking.rewards.fruitt"),
        ("binary map", [*EVAL, f"eval.task_file={r / 'binary.txt'}"], f"map '{r / 'binary.txt'}': not a text file"),
        ("missing map", [*EVAL, f"eval.task_file={r / 'no.txt'}"], f"map '{r / 'no.txt'}': cannot be read"),
        ("a directory as a map", [*EVAL, f"eval.task_file={r}"], f"map '{r}': cannot be read"),
        ("short map", [*EVAL, f"eval.task_file={r / 'short_map.txt'}"], "short_map.txt"),
        ("pool not json", [*EVAL, f"eval.pool_file={r / 'not_json.json'}"], f"pool file '{r / 'not_json.json'}'"),
        ("missing agent", [*EVAL, f"{agent}={r / 'no.pt'}"], f"{agent}: checkpoint {r / 'no.pt'} does not exist"),
        ("booby-trapped agent", [*EVAL, f"{agent}={trap}"], f"{agent}: checkpoint {trap} is refused"),
        (
            "booby-trapped world model",
            [*EVAL, "eval.modes=[worldmodel]", good_agent, f"{wm}={trap}"],
            f"{wm}: checkpoint {trap} is refused",
        ),
        (
            "booby-trapped init agent",
            [*TRAIN, f"train.init_agent={trap}"],
            f"train.init_agent: checkpoint {trap} is refused",
        ),
        (
            "booby-trapped resume",
            [*TRAIN, "resume=true", f"hydra.run.dir={f['trapped_dir']}"],
            f"checkpoint {f['trapped_dir'] / 'agent_training.pt'} is refused",
        ),
        (
            "init agent nowhere",
            [*TRAIN, f"train.init_agent={r / 'no.pt'}"],
            f"train.init_agent: checkpoint {r / 'no.pt'} does not exist",
        ),
        (
            "missing world model",
            [*EVAL, "eval.modes=[worldmodel]", good_agent, f"{wm}={r / 'no.pt'}"],
            f"{wm}: checkpoint {r / 'no.pt'} does not exist",
        ),
        ("truncated agent", [*EVAL, f"{agent}={r / 'truncated.pt'}"], f"checkpoint {r / 'truncated.pt'} is truncated"),
        (
            "a world model as an agent",
            [*EVAL, f"{agent}={run / 'worldmodel.pt'}"],
            f"checkpoint {run / 'worldmodel.pt'} is not an Obelisk checkpoint",
        ),
        ("run_dir in /proc", [*TRAIN, "run_dir=/proc/obelisk"], "run_dir='/proc/obelisk' cannot be created"),
        ("run_dir is a file", [*TRAIN, f"run_dir={r / 'a_file'}"], f"run_dir='{r / 'a_file'}' cannot be created"),
        ("hydra.run.dir in /proc", [*TRAIN, "hydra.run.dir=/proc/obelisk"], "/proc/obelisk"),
        (
            "resume with nothing to resume",
            [*TRAIN, "resume=true", f"hydra.run.dir={r / 'empty'}"],
            f"run_dir={r / 'empty'} holds no agent_training.pt",
        ),
        (
            "resume with other settings",
            [*TRAIN, "resume=true", "agent.optim.lr=0.5", "seed=3"],
            "agent.optim.lr 0.001 -> 0.5, seed 0 -> 3; set resume_accept_changes=true",
        ),
        (
            "resume a checkpoint without settings",
            [*TRAIN, "resume=true", f"hydra.run.dir={f['old']}"],
            f"checkpoint {f['old'] / 'agent_training.pt'} records no settings",
        ),
    ]


def _hashes(directory) -> dict:
    return {p.name: hashlib.sha256(p.read_bytes()).hexdigest() for p in sorted(directory.glob("*.pt"))}


def _run(f, args):
    if not any(a.startswith("hydra.run.dir=") for a in args):
        args = [*args, f"hydra.run.dir={f['run']}"]
    return run_py(*args, check=False, timeout=120)


def test_bad_inputs_exit_2_in_at_most_3_lines_naming_the_input_and_touch_no_checkpoint(inputs):
    table = cases(inputs)
    assert len(table) >= 30
    before = _hashes(inputs["run"])
    with ThreadPoolExecutor(max_workers=2) as pool:
        results = list(pool.map(lambda case: _run(inputs, case[1]), table))
    failures = []
    for (name, args, message), result in zip(table, results):
        lines = (result.stdout + result.stderr).strip().splitlines()
        if result.returncode != 2 or len(lines) > 3 or not any(message in line for line in lines):
            failures.append(f"{name}: exit {result.returncode}, {lines[-3:]}")
    assert not failures, "\n".join(failures)
    assert _hashes(inputs["run"]) == before
    assert not [p for p in inputs["run"].rglob("*") if ".tmp-" in p.name]
    assert not inputs["marker"].exists(), "a booby-trapped checkpoint ran its payload"


def test_the_booby_trap_is_armed(inputs, tmp_path):
    """Loaded as a plain pickle, the trap does create its file: the refusals above are real."""
    marker = tmp_path / "ran"
    torch.load(booby_trap(tmp_path / "trap.pt", marker), weights_only=False)
    assert marker.exists()

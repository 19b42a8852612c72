"""GPU check: the paper preset's training, the world-model stage, every evaluation mode and the
env, on CUDA, through obelisk's own code (a few minutes on an H100).

    python benchmarks/gpu_check.py [--episodes 3] [--eval-envs 5000] [--env-steps 100]

1. ``train``: ``preset=paper`` (batch 5000 = 100 tasks x 50 replicas, hidden 200), composed with
   Hydra; ``AgentTrainer.step`` for ``--episodes`` episodes: seconds per episode (the median of
   all but the first, which warms up) and the peak GPU memory (``max_memory_allocated``).
2. ``worldmodel stage``: ``train_worldmodel`` with that agent, the cpu preset's world-model
   sizes and ``--wm-episodes`` episodes per collection, 20 steps each of E/D and of P.
3. ``evaluate``: ``obelisk.evaluate.evaluate`` of the shipped ``checkpoints/cpu/agent.pt`` and
   ``worldmodel.pt`` on ``--eval-envs`` test-task envs, in every mode: simulator, worldmodel in
   each binarisation, encoded, blank and none; seconds and the real trial's mean reward.
4. ``env``: ``GridWorldEnv.step`` on the test task at ``--env-batch``: env-steps/s.

A part that fails is reported in its row, the others still run, and the exit status is 1.
Without CUDA the script prints one line and exits 2. The last line printed is one JSON object.
"""

import os

os.environ.setdefault("TQDM_DISABLE", "1")  # the stages' progress bars: tqdm reads it when torch imports it

import argparse  # noqa: E402
import functools  # noqa: E402
import json  # noqa: E402
import statistics  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import torch  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)  # run as a script from anywhere: obelisk is the checkout's
CONF = os.path.join(ROOT, "conf")
CHECKPOINTS = os.path.join(ROOT, "checkpoints", "cpu")
GIB = 2**30
DEVICE = "cuda"


def fail_without_cuda() -> None:
    from obelisk.device import check_device

    try:
        check_device(DEVICE)
    except ValueError as err:
        print(f"error: benchmarks/gpu_check.py needs a GPU: {err}", file=sys.stderr)
        sys.exit(2)


def config(run_dir: str, *overrides: str):
    from hydra import compose, initialize_config_dir

    import obelisk.schema  # noqa: F401  (registers the config schema)

    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        return compose("config", overrides=[f"device={DEVICE}", "logger=none", f"run_dir={run_dir}", *overrides])


def timed(fn):
    """``(seconds, fn())``, the GPU's queue drained before and after."""
    torch.cuda.synchronize()
    start = time.perf_counter()
    out = fn()
    torch.cuda.synchronize()
    return time.perf_counter() - start, out


def train(run_dir: str, episodes: int) -> dict:
    from obelisk.train.agent import AgentTrainer

    cfg = config(run_dir, "preset=paper", "thinking=simulator", f"train.episodes={episodes}")
    torch.cuda.reset_peak_memory_stats()
    trainer = AgentTrainer(cfg, os.path.join(run_dir, "agent_training.pt"))
    seconds = [timed(trainer.step)[0] for _ in range(episodes)]
    return {
        "trainer": trainer,
        "batch": trainer.pool.n_tasks * trainer.pool.replicas,
        "hidden": trainer.agent.hidden_size,
        "first_episode_s": seconds[0],
        "episode_s": statistics.median(seconds[1:] or seconds),
        "peak_gib": torch.cuda.max_memory_allocated() / GIB,
    }


def worldmodel_stage(run_dir: str, agent, episodes: int) -> dict:
    from obelisk.train.worldmodel import train_worldmodel

    class NoLogger:
        def log(self, metrics, step):
            pass

    data = {k: episodes for k in ("batch", "autoencoder_episodes", "predictor_episodes", "eval_episodes")}
    cfg = config(
        run_dir,
        "preset=paper",
        "thinking=simulator",
        "worldmodel=small",
        "worldmodel.autoencoder.steps=20",
        "worldmodel.predictor.steps=20",
        f"worldmodel.data.n_tasks={max(1, episodes // 10)}",
        *(f"worldmodel.data.{k}={v}" for k, v in data.items()),
    )
    torch.cuda.reset_peak_memory_stats()
    seconds, (model, metrics) = timed(lambda: train_worldmodel(cfg, agent, NoLogger(), run_dir))
    assert next(model.parameters()).device.type == DEVICE, "the world model did not train on the GPU"
    return {
        "seconds": seconds,
        "bit_error_rate": metrics["heldout/bit_error_rate"],
        "peak_gib": torch.cuda.max_memory_allocated() / GIB,
    }


EVAL_MODES = (
    [("simulator", {}), ("blank", {"mode": "simulator", "blank": True})]
    + [(f"worldmodel {b}", {"mode": "worldmodel", "binarise": b}) for b in ("threshold", "sample", "counts", "moves")]
    + [("encoded", {"mode": "encoded"}), ("none", {"mode": "none"})]
)


def evaluate_modes(run_dir: str, n_envs: int, rows: list, failed: list) -> dict:
    """Each evaluation mode with the shipped checkpoints: ``{mode: {seconds, real_reward}}``."""
    from omegaconf import OmegaConf

    from obelisk.evaluate import evaluate, load_models

    cfg = config(
        run_dir,
        "preset=cpu",
        f"eval.n_envs={n_envs}",
        f"eval.agent_checkpoint={os.path.join(CHECKPOINTS, 'agent.pt')}",
        f"eval.worldmodel_checkpoint={os.path.join(CHECKPOINTS, 'worldmodel.pt')}",
    )
    agent, worldmodel = load_models(cfg, device=torch.device(DEVICE), need_worldmodel=True)
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    base = dict(OmegaConf.to_container(cfg.thinking, resolve=True), mode="simulator")
    torch.cuda.reset_peak_memory_stats()
    results = {}
    for name, change in EVAL_MODES:
        run = functools.partial(
            evaluate, agent, env_cfg, dict(base, **change), n_envs, seed=0, worldmodel=worldmodel, device=DEVICE
        )
        result = attempt(f"evaluate {name}", functools.partial(timed, run), rows, failed)
        if result is not None:
            seconds, real_reward = result[0], result[1]["trial_reward"][-1]
            results[name] = {"seconds": round(seconds, 3), "real_reward": real_reward}
            rows.append((f"evaluate {name}", f"{seconds:.2f} s, real trial reward {real_reward:.2f}"))
    results["peak_gib"] = round(torch.cuda.max_memory_allocated() / GIB, 3)
    return results


def env_steps(batch: int, steps: int) -> float:
    """Env-steps per second of ``GridWorldEnv.step`` (random one-hot actions made on the GPU)."""
    from tensordict import TensorDict

    from obelisk.env import GridWorldEnv
    from obelisk.tasks import test_task

    env = GridWorldEnv([test_task()], replicas=batch, seed=0, device=DEVICE, max_steps=10**6)
    env.reset()
    actions = [env.action_spec.rand() for _ in range(8)]
    step = lambda i: env.step(TensorDict(action=actions[i % 8], batch_size=env.batch_size))  # noqa: E731
    for i in range(10):  # warm-up
        step(i)
    seconds, _ = timed(lambda: [step(i) for i in range(steps)])
    return batch * steps / seconds


def attempt(name: str, fn, rows: list, failed: list):
    """``fn()``, or None with a FAILED row: one broken part does not hide the others."""
    from obelisk.errors import one_line

    try:
        return fn()
    except Exception as err:  # noqa: BLE001  (reported, and the exit status says so)
        rows.append((name, f"FAILED: {type(err).__name__}: {one_line(err)}"))
        failed.append(name)
        return None


def run_all(args, run_dir: str) -> tuple[list, dict, list]:
    rows, failed = [], []
    result = {"device": torch.cuda.get_device_name(), "torch": torch.__version__}
    trained = attempt("train", lambda: train(run_dir, args.episodes), rows, failed)
    if trained is not None:
        rows += [
            ("train: seconds per episode (median after the first)", f"{trained['episode_s']:.2f} s"),
            ("train: first episode (warm-up)", f"{trained['first_episode_s']:.2f} s"),
            ("train: peak GPU memory", f"{trained['peak_gib']:.2f} GiB"),
        ]
        result.update(
            train_batch=trained["batch"],
            train_hidden=trained["hidden"],
            train_episode_s=round(trained["episode_s"], 3),
            train_first_episode_s=round(trained["first_episode_s"], 3),
            train_peak_gib=round(trained["peak_gib"], 3),
        )
        stage = attempt(
            "worldmodel stage",
            lambda: worldmodel_stage(run_dir, trained["trainer"].agent, args.wm_episodes),
            rows,
            failed,
        )
        if stage is not None:
            rows.append(
                (
                    "worldmodel stage (small, 20 + 20 steps)",
                    f"{stage['seconds']:.1f} s, peak {stage['peak_gib']:.2f} GiB",
                )
            )
            result["worldmodel_stage"] = {k: round(v, 4) for k, v in stage.items()}
    evaluated = attempt("evaluate", lambda: evaluate_modes(run_dir, args.eval_envs, rows, failed), rows, failed)
    if evaluated is not None:
        rows.append(("evaluate: peak GPU memory", f"{evaluated['peak_gib']:.2f} GiB"))
        result["evaluate"] = evaluated
    speed = attempt("env", lambda: env_steps(args.env_batch, args.env_steps), rows, failed)
    if speed is not None:
        rows.append((f"env: GridWorldEnv.step at batch {args.env_batch}", f"{speed:,.0f} env-steps/s"))
        result.update(env_batch=args.env_batch, env_steps_per_s=round(speed))
    return rows, result, failed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes", type=int, default=3, help="paper-preset training episodes")
    parser.add_argument("--wm-episodes", type=int, default=500, help="episodes per world-model collection")
    parser.add_argument("--eval-envs", type=int, default=5000)
    parser.add_argument("--env-batch", type=int, default=5000)
    parser.add_argument("--env-steps", type=int, default=100)
    args = parser.parse_args()
    fail_without_cuda()
    with tempfile.TemporaryDirectory(prefix="obelisk-gpu-check-") as run_dir:
        rows, result, failed = run_all(args, run_dir)
    print(f"{result['device']}, torch {result['torch']}")
    for name, value in rows:
        print(f"{name:<56} {value}")
    result["failed"] = failed
    print(json.dumps(result))
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()

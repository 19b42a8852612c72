"""Observation storage: the 810 grid planes written as float32 (as the env does) or as uint8.

    python benchmarks/observation_storage.py [--batch 5000] [--steps 30] [--rounds 9] [--threads 2]

A uint8 observation writes a quarter of the bytes, but every consumer then pays for it: a
dense agent casts it to float32 (``uint8 + cast``), and the sparse agent takes its nonzero
entries (``uint8 + nonzero``, against ``float32 + nonzero``). Each row times the env's real
worlds: the test task at ``--batch`` envs, after ``--steps`` random steps. Rows alternate over
``--rounds`` rounds and each reports its best. The speed-ups are float32 time over uint8 time,
measured in this process, for the planes alone and for each consumer.
The last line printed is one JSON object.
"""

import argparse
import json
import time

import torch

from obelisk.env import GridWorldEnv
from obelisk.env import observation
from obelisk.env import cells as C
from obelisk.tasks import test_task

PLANES = C.N_PLANES * C.N_CELLS


def worlds(batch: int, steps: int) -> torch.Tensor:
    """``[B, 81]`` uint8 grids of the test task after ``steps`` random steps."""
    env = GridWorldEnv([test_task()], replicas=batch, seed=0)
    env.reset()
    generator = torch.Generator().manual_seed(0)
    for _ in range(steps):
        env.advance(torch.randint(0, C.N_ACTIONS, (batch,), generator=generator))
    return env.world.grid.reshape(batch, C.N_CELLS).contiguous()


def float_planes(grid: torch.Tensor, out: torch.Tensor) -> torch.Tensor:
    return observation.binary_planes(grid, out=out)


def uint8_planes(grid: torch.Tensor, out: torch.Tensor) -> torch.Tensor:
    """One scalar compare per code into its plane (faster here than one broadcast compare)."""
    planes = out.view(grid.shape[0], C.N_PLANES, C.N_CELLS)
    for k in range(C.N_PLANES):  # plane k holds cell code k + 1 (``cells``)
        torch.eq(grid, k + 1, out=planes[:, k])
    return out


def best_of(runs: dict, rounds: int, repeats: int = 20) -> dict:
    best = dict.fromkeys(runs, float("inf"))
    for _ in range(rounds):
        for name, run in runs.items():
            start = time.perf_counter()
            for _ in range(repeats):
                run()
            best[name] = min(best[name], (time.perf_counter() - start) / repeats)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=5000)
    parser.add_argument("--steps", type=int, default=30, help="random steps before timing")
    parser.add_argument("--rounds", type=int, default=9)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    grid = worlds(args.batch, args.steps)
    as_float = torch.empty(args.batch, PLANES)
    as_uint8 = torch.empty(args.batch, PLANES, dtype=torch.uint8)
    cast = torch.empty(args.batch, PLANES)
    float_planes(grid, as_float), uint8_planes(grid, as_uint8)
    assert torch.equal(as_float, as_uint8.float()), "the two storages disagree"
    runs = {
        "float32": lambda: float_planes(grid, as_float),
        "uint8": lambda: uint8_planes(grid, as_uint8),
        "uint8 + cast": lambda: cast.copy_(uint8_planes(grid, as_uint8)),
        "float32 + nonzero": lambda: float_planes(grid, as_float).nonzero(as_tuple=True),
        "uint8 + nonzero": lambda: uint8_planes(grid, as_uint8).nonzero(as_tuple=True),
    }
    best = best_of(runs, args.rounds)
    print(f"batch {args.batch}, {args.threads} threads, {PLANES} plane values per env, best of {args.rounds} rounds")
    print(f"{'storage':<20}{'ms/step':>10}{'env-steps/s':>15}")
    for name, seconds in best.items():
        print(f"{name:<20}{seconds * 1e3:>10.3f}{args.batch / seconds:>15,.0f}")
    ratio = lambda a, b: round(best[a] / best[b], 3)  # noqa: E731
    print(
        json.dumps(
            {
                "batch": args.batch,
                "threads": args.threads,
                **{f"{name.replace(' + ', '_')}_ms": round(s * 1e3, 3) for name, s in best.items()},
                "uint8_speedup_planes": ratio("float32", "uint8"),
                "uint8_speedup_with_cast": ratio("float32", "uint8 + cast"),
                "uint8_speedup_with_nonzero": ratio("float32 + nonzero", "uint8 + nonzero"),
            }
        )
    )


if __name__ == "__main__":
    main()

"""Env throughput: the bare batched rules, GridWorldEnv through TorchRL, the plain-Python reference.

    python benchmarks/env_throughput.py [--batch 5000] [--steps 50] [--rounds 7] [--threads 2]

(a) ``rules``: exactly the work of ``GridWorldEnv._step``, called directly: one-hot action
    to index, ``rules.sample_draws``, ``rules.step``, the 837-value agent input
    (``gridworld.observe``) and the done flags.
(b) ``env``: ``env.step(td)`` through ``EnvBase.step`` (its checks and the ``"next"``
    nesting), on a td holding a random one-hot action; ``step_mdp`` is not included
    (row ``env+step_mdp`` adds it, as a rollout loop would).
(c) ``reference``: ``obelisk.env.reference.step`` on one env (steps/s times 1).

Actions are drawn before timing (a pool of random one-hot batches, cycled). The machine
may be shared, so (a) and (b) alternate over ``--rounds`` rounds and each reports its
best round (wall clock); ``envbase_overhead`` is rules speed / env speed from the same
process. Each path is timed twice in the same process: first with glibc's default malloc,
which unmaps a freed 16.7 MB observation so that the next step faults its pages in again,
then after ``obelisk.memory.keep_freed_blocks()`` (what ``run.py`` does).
``kept_blocks_speedup`` is the env's ratio of the two; the other fields are the kept-blocks
figures. The faults column counts minor page faults per step, over all rounds. The CPU column
(process time per step, all threads) and the load average show contention: on a busy 2-core
machine a 2-thread run waits for its second thread at every parallel op, so wall time far
exceeds CPU time / threads.
The last line printed is one JSON object.
"""

import argparse
import json
import os
import random
import resource
import time

import torch
from tensordict import TensorDict
from torchrl.envs.utils import step_mdp

from obelisk.env import GridWorldEnv, rules
from obelisk.env import cells as C
from obelisk.env.gridworld import action_index, observe
from obelisk.env.reference import RefWorld
from obelisk.env.reference import step as reference_step
from obelisk.memory import keep_freed_blocks
from obelisk.tasks import test_task


def action_pool(batch: int, size: int = 8, seed: int = 0) -> list[torch.Tensor]:
    generator = torch.Generator().manual_seed(seed)
    indices = torch.randint(0, C.N_ACTIONS, (size, batch), generator=generator)
    return list(torch.nn.functional.one_hot(indices, C.N_ACTIONS).bool())


def time_rules(env: GridWorldEnv, actions, steps: int) -> tuple[float, float]:
    """Wall and CPU seconds per batched step of the bare rules (state kept in locals)."""
    world, t = env.world, torch.zeros(env.batch_size[0], dtype=torch.long)
    generator = torch.Generator().manual_seed(1)
    start, cpu = time.perf_counter(), time.process_time()
    for i in range(steps):
        action = action_index(actions[i % len(actions)])
        draws = rules.sample_draws(generator, env.batch_size[0])
        world, reward = rules.step(world, action, draws, env.rewards, env.dynamics)
        t = t + 1
        obs = observe(world, reward, action, t, env.max_steps)  # kept until the next, as a loop would
        done = (t >= env.max_steps).view(-1, 1)
    del obs, done
    return (time.perf_counter() - start) / steps, (time.process_time() - cpu) / steps


def time_env(env: GridWorldEnv, actions, steps: int, with_step_mdp: bool = False):
    """Wall and CPU seconds per ``env.step`` (optionally followed by ``step_mdp``)."""
    env.reset()
    start, cpu = time.perf_counter(), time.process_time()
    for i in range(steps):  # a fresh input each step: a kept one would keep its "next" alive
        out = env.step(TensorDict({"action": actions[i % len(actions)]}, batch_size=env.batch_size))
        if with_step_mdp:
            step_mdp(out)
    return (time.perf_counter() - start) / steps, (time.process_time() - cpu) / steps


def time_reference(steps: int) -> float:
    """Seconds per step of the plain-Python reference on one env of the test task."""
    rng = random.Random(0)
    generator = torch.Generator().manual_seed(2)
    draws = [rules.sample_draws(generator, 1)[0].tolist() for _ in range(64)]
    actions = [rng.randrange(C.N_ACTIONS) for _ in range(steps)]
    rewards, dynamics = rules.Rewards(), rules.Dynamics()
    start_world = world = RefWorld.from_rows(test_task().rows)
    start = time.perf_counter()
    for i in range(steps):
        world, _ = reference_step(world, actions[i], draws[i % 64], rewards, dynamics)
        if i % 30 == 29:
            world = start_world
    return (time.perf_counter() - start) / steps


def minor_faults() -> int:
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt


def best_rounds(runs: dict, rounds: int, steps: int) -> tuple[dict, dict]:
    """Each run's best (wall, cpu) seconds per step over ``rounds`` alternating rounds, and its
    minor page faults per step over all of them."""
    best, faults = {name: (1e9, 1e9) for name in runs}, dict.fromkeys(runs, 0)
    for _ in range(rounds):
        for name, run in runs.items():
            before = minor_faults()
            best[name] = min(best[name], run())
            faults[name] += minor_faults() - before
    return best, {name: count / (rounds * steps) for name, count in faults.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=5000)
    parser.add_argument("--steps", type=int, default=20, help="batched steps per round")
    parser.add_argument("--rounds", type=int, default=15)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--reference-steps", type=int, default=3000)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    env = GridWorldEnv([test_task()], replicas=args.batch, seed=0, max_steps=30)
    actions = action_pool(args.batch)
    load_before = os.getloadavg()[0]
    warm_until = time.perf_counter() + 2.0  # thread pool, allocator and caches settle
    while time.perf_counter() < warm_until:
        time_rules(env, actions, 5), time_env(env, actions, 5)
    runs = {
        "rules": lambda: time_rules(env, actions, args.steps),
        "env": lambda: time_env(env, actions, args.steps),
        "env+step_mdp": lambda: time_env(env, actions, args.steps, True),
    }
    # glibc's own behaviour first: once set, its mmap threshold no longer adapts.
    default, default_faults = best_rounds(
        {f"{name} (default malloc)": run for name, run in runs.items() if name != "env+step_mdp"},
        args.rounds,
        args.steps,
    )
    kept = keep_freed_blocks()
    best, faults = best_rounds(runs, args.rounds, args.steps)
    best, faults = {**best, **default}, {**faults, **default_faults}
    best["reference"] = (time_reference(args.reference_steps),) * 2
    speed = {name: args.batch / wall for name, (wall, _) in best.items()}
    speed["reference"] = 1.0 / best["reference"][0]
    load = (load_before, os.getloadavg()[0])
    print(
        f"batch {args.batch}, {args.threads} threads, best of {args.rounds} rounds of "
        f"{args.steps} steps, load average {load[0]:.2f} -> {load[1]:.2f} on {os.cpu_count()} CPUs; "
        f"freed blocks kept (obelisk.memory, as run.py): {kept}"
    )
    print(f"{'path':<24}{'ms/step':>10}{'cpu ms/step':>13}{'env-steps/s':>15}{'faults/step':>13}")
    for name, (wall, cpu) in best.items():
        fault_column = f"{faults[name]:>13,.0f}" if name in faults else ""
        print(f"{name:<24}{wall * 1e3:>10.3f}{cpu * 1e3:>13.3f}{speed[name]:>15,.0f}{fault_column}")
    result = {
        "batch": args.batch,
        "threads": args.threads,
        "rules_steps_per_s": round(speed["rules"]),
        "env_steps_per_s": round(speed["env"]),
        "env_step_mdp_steps_per_s": round(speed["env+step_mdp"]),
        "reference_steps_per_s": round(speed["reference"]),
        "envbase_overhead": round(best["env"][0] / best["rules"][0], 3),
        "env_vs_reference": round(speed["env"] / speed["reference"], 1),
        "env_default_malloc_steps_per_s": round(speed["env (default malloc)"]),
        "kept_blocks_speedup": round(speed["env"] / speed["env (default malloc)"], 3),
        "env_faults_per_step": round(faults["env"]),
        "env_default_malloc_faults_per_step": round(faults["env (default malloc)"]),
        "load_average": [round(x, 2) for x in load],
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()

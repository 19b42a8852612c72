"""World-model env steps/s against the simulator's, at the evaluation batch, in the same run.

    python benchmarks/worldmodel_throughput.py [--batch 5000] [--steps 30] [--sizes small|default]

Both envs are stepped through ``EnvBase.step`` with the same random one-hot actions;
the world model has the configured sizes (``small``: the cpu preset's 256/256,
``default``: the paper's 800/500) and random weights, which cost the same as trained ones.
It is timed with each binarisation of D's output that costs differently: ``threshold`` (the
paper) and ``moves`` (the configs' default since ``bfb6790``, 2026-12-18).
The last line printed is one JSON object.
"""

import argparse
import json
import time

import torch
import yaml

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import test_task
from obelisk.worldmodel import WorldModel, WorldModelEnv

TIMED = ("threshold", "moves")


def steps_per_second(env, steps: int) -> float:
    td = env.reset()
    generator = torch.Generator().manual_seed(0)
    actions = torch.nn.functional.one_hot(
        torch.randint(0, C.N_ACTIONS, (steps, env.batch_size[0]), generator=generator), C.N_ACTIONS
    )
    td["action"] = actions[0]
    env.step(td)  # warm-up
    start = time.perf_counter()
    for i in range(steps):
        td["action"] = actions[i]
        env.step(td)
    return steps * env.batch_size[0] / (time.perf_counter() - start)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--batch", type=int, default=5000)
    parser.add_argument("--steps", type=int, default=30)
    parser.add_argument("--sizes", default="small", choices=["small", "default"])
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    with open(f"conf/worldmodel/{args.sizes}.yaml") as f:
        sizes = yaml.safe_load(f)["sizes"]
    simulator = GridWorldEnv([test_task()], replicas=args.batch, seed=0)
    model = WorldModel(**sizes).eval()
    with torch.no_grad():
        sim = steps_per_second(simulator, args.steps)
        wm = {how: steps_per_second(WorldModelEnv(model, simulator, seed=0, binarise=how), args.steps) for how in TIMED}
    print(f"batch {args.batch}, world model {sizes}, {args.threads} threads")
    print(f"{'simulator (GridWorldEnv)':<36} {sim:14,.0f} env-steps/s")
    for how, rate in wm.items():
        print(
            f"{'world model (WorldModelEnv), ' + how:<36} {rate:14,.0f} env-steps/s  (simulator / it: {sim / rate:.1f})"
        )
    print(
        json.dumps(
            {
                "batch": args.batch,
                "sizes": args.sizes,
                "simulator_steps_per_s": round(sim),
                **{f"worldmodel_{how}_steps_per_s": round(rate) for how, rate in wm.items()},
                **{f"slowdown_{how}": round(sim / rate, 2) for how, rate in wm.items()},
            }
        )
    )


if __name__ == "__main__":
    main()

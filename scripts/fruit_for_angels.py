"""Does the agent dig into the angels family's rooms at all? Its maps with fruit trees for the angels.

The angels family (``obelisk.tasks.families.angels``) asks the agent to dig the angels' door with its
one killer. An agent that never digs there has no imagined trial in which the angels kill a zombie, so
its causal test cannot move. This probe separates the digging from the angels: each map of a split
(``--split``, the validation split by default) with every angel a fruit tree and every zombie gone, so
the only reward is the fruit behind the angels' door, dug with the one killer. It prints the reward of
each trial after simulator, blank and no thinking (the fruit eaten), beside the same on 50 drawn corner
rooms reached from as far (``obelisk.tasks.rooms``' ``reach`` kind) and 50 strip rooms
(``obelisk.tasks.strips``: rooms behind a wall across the map, as the family's), both from the stream of
seed 1, then one JSON line. The maps are probe maps only: no training task is built from them.

    python scripts/fruit_for_angels.py --agent <agent.pt> [--envs 1024] [--split validation]
"""

import argparse
import json
import os
import sys
from dataclasses import replace

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from lookalike_transfer import CONDITIONS  # noqa: E402  simulator, blank and none

from obelisk.agent.checkpoint import load_agent  # noqa: E402
from obelisk.env import GridWorldEnv  # noqa: E402
from obelisk.env import cells as C  # noqa: E402
from obelisk.episode import evaluate  # noqa: E402
from obelisk.tasks import Task, test_task  # noqa: E402
from obelisk.tasks.families.suite import FAMILIES  # noqa: E402
from obelisk.tasks.rooms import fruit_rooms  # noqa: E402
from obelisk.tasks.strips import strip_rooms  # noqa: E402

SWAP = {C.ANGEL: C.TREE, C.ZOMBIE: C.EMPTY}


def fruit_for_angels(split: str) -> list[Task]:
    """The angels family's ``split`` maps with fruit trees for angels and no zombies."""
    swap = lambda rows: tuple(tuple(SWAP.get(v, v) for v in row) for row in rows)  # noqa: E731
    return [replace(m.task, rows=swap(m.task.rows)) for m in FAMILIES["angels"].split(split)]


def eaten(agent, tasks: list[Task], n_envs: int, seed: int) -> dict[str, dict]:
    """Each trial's mean reward (the fruit eaten) and the real trial's s.e., by condition."""
    out = {}
    for mode, thinking in CONDITIONS.items():
        result = evaluate(agent, {}, thinking, n_envs, seed, task=tasks)
        out[mode] = {"trials": result["trial_reward"], "real_se": result["trial_reward_se"][-1]}
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=1024)
    parser.add_argument("--split", choices=("validation", "test"), default="validation")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    torch.set_num_threads(2)
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    maps = {
        f"angels {args.split}, fruit for angels": fruit_for_angels(args.split),
        "corner rooms reached from as far": fruit_rooms(50, torch.Generator().manual_seed(1), kind="reach"),
        "strip rooms": strip_rooms(50, torch.Generator().manual_seed(1)),
    }
    rows = {}
    print(f"{'maps':<36}{'condition':<11}reward: trials 1 / 2 / 3 / real (s.e.)")
    for name, tasks in maps.items():
        rows[name] = table = eaten(agent, tasks, args.envs, args.seed)
        for mode, r in table.items():
            print(f"{name:<36}{mode:<11}{' / '.join(f'{v:.3f}' for v in r['trials'])} ({r['real_se']:.3f})")
    print(json.dumps({"agent": args.agent, "envs": args.envs, "split": args.split, "maps": rows}))


if __name__ == "__main__":
    main()

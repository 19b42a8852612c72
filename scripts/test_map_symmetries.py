"""The agent on the paper's test map in each of the 8 symmetries of the square: P(angel door) in the
real trial after simulator thinking, blank thinking and no thinking, and the thinking value
(simulator minus the better control), then one JSON line.

    python scripts/test_map_symmetries.py [--agent checkpoints/cpu/agent.pt] [--envs 1000] [--seed 0] [--unrevealed]

``--unrevealed``: the imagined trials are shown as the real one (``thinking.reveal_real_trial=false``),
for an agent trained so.

Each symmetry is played as its own map, never flipped at random: ``id`` is the map as the paper
draws it, ``flip`` its left-right mirror (the two that ``stage=evaluate`` mixes), and the six others
are its quarter turns and their mirrors (``obelisk.tasks.families.maps.symmetry``).
"""

import argparse
import dataclasses
import json

import torch

from obelisk.agent import load_agent
from obelisk.env import GridWorldEnv
from obelisk.episode import evaluate
from obelisk.schema import ThinkingConfig
from obelisk.tasks import Task, test_task
from obelisk.tasks.families.maps import SYMMETRY_NAMES, symmetry

CONDITIONS = {
    "simulator": ThinkingConfig(mode="simulator"),
    "blank": ThinkingConfig(mode="simulator", blank=True),
    "none": ThinkingConfig(mode="none"),
}


def door_rates(agent, task: Task, n_envs: int, seed: int, reveal: bool = True) -> dict:
    """P(angel door) in the real trial under each condition, and the thinking value."""
    out = {
        name: evaluate(agent, {}, dataclasses.replace(thinking, reveal_real_trial=reveal), n_envs, seed, task=task)[
            "door_open"
        ][-1]
        for name, thinking in CONDITIONS.items()
    }
    out["thinking_value"] = round(out["simulator"] - max(out["blank"], out["none"]), 4)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--unrevealed", action="store_true", help="thinking.reveal_real_trial=false")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    rows = {}
    print(f"{'symmetry':<16}{'simulator':>10}{'blank':>8}{'none':>8}{'value':>8}")
    for s, name in enumerate(SYMMETRY_NAMES):
        task = dataclasses.replace(test_task(), rows=symmetry(test_task().rows, s), name=f"test/{name}")
        rows[name] = r = door_rates(agent, task, args.envs, args.seed, reveal=not args.unrevealed)
        print(f"{name:<16}{r['simulator']:>10.3f}{r['blank']:>8.3f}{r['none']:>8.3f}{r['thinking_value']:>8.3f}")
    print(
        json.dumps(
            {
                "agent": args.agent,
                "envs": args.envs,
                "seed": args.seed,
                "reveal_real_trial": not args.unrevealed,
                "door_open_real": rows,
            }
        )
    )


if __name__ == "__main__":
    main()

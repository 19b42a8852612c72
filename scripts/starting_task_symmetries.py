"""Is a starting task's skill a habit of its one map? The agent on a starting task in each of the 8
symmetries of the square: the real trial's reward after simulator thinking, blank thinking and no
thinking, beside the chance level of one trial of random actions on the same envs, then one JSON line.

    python scripts/starting_task_symmetries.py [--agent checkpoints/cpu/agent.pt] [--task dig_to_trees] [--envs 500]

``id`` is the map as trained on; the others are its quarter turns and their mirrors
(``obelisk.tasks.families.maps.symmetry``), each played as its own map. A skill of the task holds
under all eight; a habit of the map holds only where the symmetry leaves the map as it was
(``dig_to_trees`` is its own mirror both ways: ``rot180``, ``flip`` and ``flip_rot180`` are the map as
trained on, and the four others are its doors in columns).
"""

import argparse
import dataclasses
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from lookalike_transfer import CONDITIONS  # noqa: E402  simulator, blank and no thinking
from unseen_rooms import random_policy_harvest  # noqa: E402

from obelisk.agent import load_agent  # noqa: E402
from obelisk.env import GridWorldEnv  # noqa: E402
from obelisk.episode import evaluate  # noqa: E402
from obelisk.tasks import Task, test_task  # noqa: E402
from obelisk.tasks.families.maps import SYMMETRY_NAMES, symmetry  # noqa: E402
from obelisk.tasks.library import starting_tasks  # noqa: E402


def symmetries(task: Task) -> list[Task]:
    """``task`` under each of the 8 symmetries, named ``f"{task.name}/{symmetry}"``."""
    return [
        dataclasses.replace(task, rows=symmetry(task.rows, s), name=f"{task.name}/{name}")
        for s, name in enumerate(SYMMETRY_NAMES)
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--task", default="dig_to_trees", help="a starting task's name (obelisk.tasks.library)")
    parser.add_argument("--envs", type=int, default=500)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    (task,) = starting_tasks([args.task])
    rows = {}
    print("| symmetry | real trial: simulator | blank | none | random actions |\n|---|---|---|---|---|")
    for moved in symmetries(task):
        name = moved.name.split("/")[1]
        rows[name] = {
            c: evaluate(agent, {}, t, args.envs, args.seed, task=moved)["trial_reward"][-1]
            for c, t in CONDITIONS.items()
        }
        rows[name]["random_policy"] = random_policy_harvest([moved], args.envs, args.seed)[0]
        print(f"| {name} | " + " | ".join(f"{v:.3f}" for v in rows[name].values()) + " |")
    print(
        json.dumps({"agent": args.agent, "task": args.task, "envs": args.envs, "seed": args.seed, "real_reward": rows})
    )


if __name__ == "__main__":
    main()

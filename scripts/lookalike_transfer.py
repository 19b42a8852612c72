"""Does an agent's use of an imagined taste carry over to fruit maps it never trained on?

Each map is played twice: as drawn (fruit pays 1) and as its poison look-alike (``Task.fruit_scale=-1``:
the same observations, the fruit costs 1, in the imagination and the real trial alike). Only tasting
tells the two apart, and an imagined trial tastes for free, so an agent that uses what it imagined
eats less in the real trial of the poison map after simulator thinking than after blank or no
thinking. For each map and twin it prints the real-trial reward after simulator thinking, blank
thinking and no thinking, and the thinking value (simulator minus the better control, with its
standard error), then one JSON line.

    python scripts/lookalike_transfer.py [--agent checkpoints/cpu/agent.pt] [--envs 1000] [--seed 0]

``fruit_trees`` is the paper's starting task (on which ``experiment=research/twins`` trains its poison
twin); the other maps are drawn here, of fruit trees and stone only, and no training recipe uses them.
They were kept from nine drawn for the purpose because the shipped agent, which never trained on a twin,
eats on them with no thinking. Six it leaves alone (a row, a column and orchards in the other three corners,
two or more steps away): its fruit-seeking goes to the top-left corner and to trees next to it. The ninth, an
open orchard in the top-left corner, is ``orchard_walled`` without its wall.
"""

import argparse
import dataclasses
import json
import math

import torch

from obelisk.agent import load_agent
from obelisk.env import GridWorldEnv
from obelisk.episode import evaluate
from obelisk.schema import ThinkingConfig
from obelisk.tasks import Task, test_task
from obelisk.tasks.library import starting_tasks

CONDITIONS = {
    "simulator": ThinkingConfig(mode="simulator"),
    "blank": ThinkingConfig(mode="simulator", blank=True),
    "none": ThinkingConfig(mode="none"),
}
NEW_MAPS = {
    # Six trees round the agent, two of them next to it.
    "orchard_ring": """
        .........
        .........
        ...T.T...
        .........
        ...T@T...
        .........
        ...T.T...
        .........
        .........
    """,
    # Four trees behind an L of stone, reached round its end.
    "orchard_walled": """
        TT.#.....
        TT.#.....
        ...#.....
        .###.....
        ....@....
        .........
        .........
        .........
        .........
    """,
}


def maps() -> list[Task]:
    """The reference starting task, then the new maps."""
    return starting_tasks(["fruit_trees"]) + [Task.from_ascii(text, name=name) for name, text in NEW_MAPS.items()]


def real_trial(agent, task: Task | list[Task], n_envs: int, seed: int) -> dict:
    """The real trial's reward (and s.e.) under each condition, every trial's, and the thinking value."""
    out = {}
    for name, thinking in CONDITIONS.items():
        result = evaluate(agent, {}, thinking, n_envs, seed, task=task)
        trials = [round(r, 4) for r in result["trial_reward"]]  # the imagined trials', then the real one's
        out[name] = {"reward": trials[-1], "se": round(result["trial_reward_se"][-1], 4), "trials": trials}
    best = max(("blank", "none"), key=lambda name: out[name]["reward"])
    out["thinking_value"] = round(out["simulator"]["reward"] - out[best]["reward"], 4)
    out["thinking_value_se"] = round(math.hypot(out["simulator"]["se"], out[best]["se"]), 4)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    rows = {}
    print(f"{'map':<16}{'twin':<8}{'simulator':>10}{'blank':>8}{'none':>8}{'value':>8}{'s.e.':>7}")
    for task in maps():
        for twin, scale in (("fruit", 1.0), ("poison", -1.0)):
            played = dataclasses.replace(task, fruit_scale=scale, name=f"{task.name}/{twin}")
            rows[played.name] = r = real_trial(agent, played, args.envs, args.seed)
            print(
                f"{task.name:<16}{twin:<8}{r['simulator']['reward']:>10.3f}{r['blank']['reward']:>8.3f}"
                f"{r['none']['reward']:>8.3f}{r['thinking_value']:>8.3f}{r['thinking_value_se']:>7.3f}"
            )
    print(json.dumps({"agent": args.agent, "envs": args.envs, "seed": args.seed, "real_trial": rows}))


if __name__ == "__main__":
    main()

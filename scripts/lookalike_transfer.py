"""Does an agent's use of an imagined taste carry over to fruit maps it never trained on?

Each map is played twice: as drawn (fruit pays 1) and as its poison look-alike (``Task.fruit_scale=-1``:
the same observations, the fruit costs 1, in the imagination and the real trial alike). Only tasting
tells the two apart, and an imagined trial tastes for free, so an agent that uses what it imagined
eats less in the real trial of the poison map after simulator thinking than after blank or no
thinking. For each map and twin it prints the real-trial reward after simulator thinking, blank
thinking, blind thinking and no thinking, the thinking value (simulator minus the better of blank and
none, with its standard error) and the strict value (simulator minus the best of blank, blind and
none), then one JSON line. Blank thinking still shows what its unseeing actions are paid, a poison
tasted by chance included; blind thinking shows nothing of the task.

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
# The blind control (``thinking=blind``): imagined observations and rewards all zero.
BLIND = ThinkingConfig(mode="simulator", blank=True, hide_imagined_rewards=True)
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
    """The real trial's reward (and s.e.) under each condition and blind thinking, every trial's, the
    thinking value (against blank and none) and the strict value (against blank, blind and none)."""
    out = {}
    for name, thinking in {**CONDITIONS, "blind": BLIND}.items():
        result = evaluate(agent, {}, thinking, n_envs, seed, task=task)
        trials = [round(r, 4) for r in result["trial_reward"]]  # the imagined trials', then the real one's
        out[name] = {"reward": trials[-1], "se": round(result["trial_reward_se"][-1], 4), "trials": trials}
    for key, controls in (("thinking_value", ("blank", "none")), ("strict_value", ("blank", "blind", "none"))):
        best = max(controls, key=lambda name: out[name]["reward"])
        out[key] = round(out["simulator"]["reward"] - out[best]["reward"], 4)
        out[f"{key}_se"] = round(math.hypot(out["simulator"]["se"], out[best]["se"]), 4)
    return out


def row(label: str, r: dict) -> str:
    """One printed line: the real-trial reward under each condition and both values."""
    rewards = "".join(f"{r[c]['reward']:>10.3f}" for c in ("simulator", "blank", "blind", "none"))
    values = "".join(f"{r[k]:>8.3f}{r[k + '_se']:>7.3f}" for k in ("thinking_value", "strict_value"))
    return f"{label}{rewards}{values}"


HEADER = "".join(f"{c:>10}" for c in ("simulator", "blank", "blind", "none")) + (
    f"{'value':>8}{'s.e.':>7}{'strict':>8}{'s.e.':>7}"
)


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
    print(f"{'map':<16}{'twin':<8}{HEADER}")
    for task in maps():
        for twin, scale in (("fruit", 1.0), ("poison", -1.0)):
            played = dataclasses.replace(task, fruit_scale=scale, name=f"{task.name}/{twin}")
            rows[played.name] = r = real_trial(agent, played, args.envs, args.seed)
            print(row(f"{task.name:<16}{twin:<8}", r))
    print(json.dumps({"agent": args.agent, "envs": args.envs, "seed": args.seed, "real_trial": rows}))


if __name__ == "__main__":
    main()

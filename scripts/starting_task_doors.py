"""P(door dug) in each trial on starting tasks that have an angels' door, after simulator and blank thinking.

Do the agent's training tasks most like the test task show the harm that simulator thinking
does on the test task (docs/findings.md, "What the agent imagines on each side")?

    python scripts/starting_task_doors.py --agent <agent.pt> --envs 500 [hydra overrides]
"""

import dataclasses
import argparse
import os

from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.episode import evaluate
from obelisk.evaluate import load_models
from obelisk.tasks.library import starting_tasks

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")
TASKS = ("dig_to_the_angels", "dig_to_the_angels_mirror")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=500)
    parser.add_argument("--tasks", nargs="+", default=list(TASKS))
    args, overrides = parser.parse_known_args()
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config", overrides=["logger=none", "run_dir=.", f"eval.agent_checkpoint={args.agent}", *overrides]
        )
    agent, _ = load_models(cfg, None, None, "cpu", need_worldmodel=False)
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    thinking = OmegaConf.to_object(cfg.thinking)
    print("| task | thinking | P(door), trials 1 / 2 / 3 / real | real-trial reward |\n|---|---|---|---|")
    for task in starting_tasks(args.tasks):
        for blank in (False, True):
            r = evaluate(
                agent,
                env_cfg,
                dataclasses.replace(thinking, mode="simulator", blank=blank),
                args.envs,
                seed=int(cfg.seed),
                task=task,
            )
            doors = " / ".join(f"{v:.3f}" for v in r["door_open"]) if r["door_open"] else "-"
            print(f"| {task.name} | {'blank' if blank else 'simulator'} | {doors} | {r['trial_reward'][-1]:.2f} |")


if __name__ == "__main__":
    main()

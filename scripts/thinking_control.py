"""A positive control for thinking: can this pipeline learn to use what it imagines at all?

Two tasks share one map, a ring of fruit trees around the agent. In ``fruit_ring`` a fruit
is worth +1; in ``fruit_ring_poison`` (``Task.reward_scale=-1``) it is worth -1. The agent
cannot tell them apart by looking: it must try a fruit. The imagined trials (the simulator,
as in training) give it that for free, so an agent that uses its imagination harvests in
the real trial of ``fruit_ring`` and keeps away in ``fruit_ring_poison``.

The agent trains (A2C on the real trial only, as ``stage=train_agent``) on a pool of the
two tasks, half each, with no generation events. Every ``--eval-every`` episodes it plays
both tasks in three imaginations:

* ``simulator``: the true one.
* ``flipped``: fruit worth the opposite inside the imagination only (``thinking.rewards``, as
  the paper's Table 2 does with the angels' reward). An agent that uses what it imagines
  is misled: it eats the poison and avoids the food.
* ``blank``: all-zero imagined observations (imagined rewards still shown).

The thinking effect is ``simulator`` minus ``flipped`` in the real trial.

    python scripts/thinking_control.py --episodes 1000 --out <run_dir> [overrides]

It checkpoints to ``--out`` every 50 episodes and resumes from there; one JSON line per
evaluation goes to ``--out/control.jsonl`` and stdout.
"""

import argparse
import json
import os
import time
from dataclasses import replace

import torch
from hydra import compose, initialize_config_dir

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.curriculum import tile
from obelisk.episode import evaluate
from obelisk.schema import ThinkingConfig
from obelisk.tasks import Task
from obelisk.train.agent import AgentTrainer

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")
FRUIT_RING = """
.........
.........
..T.T.T..
.........
..T.@.T..
.........
..T.T.T..
.........
.........
"""


# The easier map: four trees next to the agent, so one move eats and the sign acts on that move
# directly; in the ring every use of the sign is an interaction with where the trees are.
FRUIT_CROSS = """
.........
.........
.........
....T....
...T@T...
....T....
.........
.........
.........
"""
MAPS = {"ring": FRUIT_RING, "cross": FRUIT_CROSS}


def control_tasks(layout: str = "ring") -> list[Task]:
    """The food task and its poison look-alike (named ``fruit_ring`` and ``fruit_ring_poison``
    whatever the layout, so that logs compare)."""
    food = Task.from_ascii(MAPS[layout], name="fruit_ring")
    return [food, replace(food, name="fruit_ring_poison", reward_scale=-1.0)]


def evaluate_control(trainer, n_envs: int, seed: int, layout: str = "ring") -> dict:
    """Real-trial (and first-trial) reward per task in the three imaginations."""
    base = ThinkingConfig(
        mode="simulator", n_thinking_trials=trainer.thinking.n_thinking_trials, trial_steps=trainer.thinking.trial_steps
    )
    modes = {
        "simulator": base,
        "flipped": replace(base, rewards={"fruit": -trainer.env_cfg["rewards"]["fruit"]}),
        "blank": replace(base, blank=True),
    }
    out = {}
    for mode, thinking in modes.items():
        for task in control_tasks(layout):
            result = evaluate(trainer.agent, trainer.env_cfg, thinking, n_envs, seed=seed, task=task)
            rewards = result["trial_reward"]
            out[f"{mode}/{task.name}/trial1"] = round(rewards[0], 3)
            out[f"{mode}/{task.name}/real"] = round(rewards[-1], 3)
            out[f"{mode}/{task.name}/real_se"] = round(result["trial_reward_se"][-1], 3)
        out[f"{mode}/real_mean"] = round(
            (out[f"{mode}/fruit_ring/real"] + out[f"{mode}/fruit_ring_poison/real"]) / 2, 3
        )
    out["thinking_effect"] = round(out["simulator/real_mean"] - out["flipped/real_mean"], 3)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=1000)
    parser.add_argument("--eval-every", type=int, default=100)
    parser.add_argument("--eval-envs", type=int, default=1000, help="per task")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--out", required=True)
    parser.add_argument(
        "--map",
        choices=sorted(MAPS),
        default="ring",
        help="ring: 8 trees two cells away; cross: 4 trees next to the agent",
    )
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config",
            overrides=[
                "thinking=simulator",
                "logger=none",
                f"run_dir={args.out}",
                f"curriculum.pretrain_episodes={args.episodes}",
                *args.overrides,
            ],
        )
    os.makedirs(args.out, exist_ok=True)
    trainer = AgentTrainer(cfg, os.path.join(args.out, "agent_training.pt"))
    trainer.pool.set_tasks(tile(control_tasks(args.map), trainer.pool.n_tasks))
    if os.path.exists(trainer.checkpoint_path):
        trainer.load()
    log = os.path.join(args.out, "control.jsonl")
    start = time.time()
    while trainer.episode < args.episodes:
        metrics = trainer.step()
        if trainer.episode % 50 == 0:
            trainer.save()
        if trainer.episode % args.eval_every == 0 or trainer.episode == 1:
            row = {
                "episode": trainer.episode,
                "s": round(time.time() - start),
                "train_real": round(metrics[f"train/trial{cfg.thinking.n_thinking_trials + 1}_reward"], 3),
                **evaluate_control(trainer, args.eval_envs, seed=trainer.episode, layout=args.map),
            }
            with open(log, "a") as f:
                f.write(json.dumps(row) + "\n")
            print(json.dumps(row), flush=True)
    trainer.save()


if __name__ == "__main__":
    main()

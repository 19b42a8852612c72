"""Skill probe: how fast does a training config learn the 10 starting tasks' skills?

Pre-trains an agent from scratch on the starting tasks only (``curriculum.pretrain_episodes``
is set to the episode count, so no task is ever generated), then plays each starting task
once on ``--envs`` envs and prints its last-trial reward (and the thinking trials' before it), then
their mean and one JSON line.
Any Hydra override of ``conf/`` may follow; ``thinking=none`` (one real trial) is 4x cheaper
and isolates the skills from thinking.

    python scripts/skill_probe.py --episodes 400 thinking=none agent.optim.lr=3e-3
    python scripts/skill_probe.py --agent checkpoints/cpu/agent.pt thinking=simulator  # no training
    python scripts/skill_probe.py --agent <run_dir>/agent_training.pt thinking=simulator  # a run's checkpoint
    python scripts/skill_probe.py --agent <run_dir>/agent_training.pt --blank thinking=simulator  # blank thinking
    python scripts/skill_probe.py --task kill_cows --episodes 300 thinking=none  # one task only
    python scripts/skill_probe.py --agent A.pt thinking.rewards.fruit=-1.0  # fruit flipped in imagination only
    python scripts/skill_probe.py --agent A.pt --mirror thinking=simulator  # each task's mirror image
"""

import argparse
import dataclasses
import json
import os
import time

import torch
from hydra import compose, initialize_config_dir

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.agent.checkpoint import load_agent
from obelisk.curriculum import tile
from obelisk.episode import evaluate
from obelisk.tasks.library import starting_tasks
from obelisk.train.agent import AgentTrainer

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")


def parse_args() -> argparse.Namespace:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--episodes", type=int, default=400)
    parser.add_argument("--envs", type=int, default=500)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--agent", default=None, help="evaluate this agent checkpoint instead of training")
    parser.add_argument("--task", default=None, help="pre-train on this starting task only (tiled)")
    parser.add_argument(
        "--out", default=os.path.join("outputs", "skill_probe"), help="run directory (checkpoint, agent)"
    )
    parser.add_argument(
        "--blank", action="store_true", help="score with blank imagined observations (what thinking is worth: compare)"
    )
    parser.add_argument(
        "--mirror",
        action="store_true",
        help="score each task's mirror image (left-right) instead: one-sided skills show",
    )
    parser.add_argument("overrides", nargs="*")
    return parser.parse_args()


def trained(args: argparse.Namespace) -> tuple[AgentTrainer, list, float]:
    """The trainer with its agent trained for ``--episodes`` (or loaded from ``--agent``), the tasks to
    score, and the seconds that training (or loading) took."""
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config",
            overrides=[
                "logger=none",
                f"run_dir={args.out}",
                f"curriculum.pretrain_episodes={args.episodes}",
                *args.overrides,
            ],
        )
    os.makedirs(args.out, exist_ok=True)
    trainer = AgentTrainer(cfg, os.path.join(args.out, "agent_training.pt"))
    tasks = starting_tasks(cfg.curriculum.starting_tasks)
    if args.task:
        try:
            tasks = starting_tasks([args.task])
        except ValueError as err:
            raise SystemExit(f"--task {args.task!r}: {err}") from None
        trainer.pool.set_tasks(tile(tasks, trainer.pool.n_tasks))
    start = time.time()
    if args.agent:
        trainer.agent, _ = load_agent(args.agent, *_specs())
        return trainer, tasks, time.time() - start
    for episode in range(args.episodes):
        metrics = trainer.step()
        if (episode + 1) % 50 == 0:
            print(
                f"episode {episode + 1}: last-trial reward {metrics[f'train/trial{_trials(cfg)}_reward']:.2f}, "
                f"entropy {metrics['train/entropy']:.3f}, {time.time() - start:.0f} s",
                flush=True,
            )
    trainer.save()
    return trainer, tasks, time.time() - start


def print_table(trials: dict[str, list[float]]) -> float:
    """The markdown table of each task's trial rewards; returns the mean last-trial reward."""
    n = len(next(iter(trials.values())))
    print("| task | last-trial reward |" + "".join(f" trial {k + 1} |" for k in range(n - 1)))
    print("|---|---|" + "---|" * (n - 1))
    for name, by_trial in trials.items():
        print(f"| {name} | {by_trial[-1]:.3f} |" + "".join(f" {r:.3f} |" for r in by_trial[:-1]))
    mean = sum(by_trial[-1] for by_trial in trials.values()) / len(trials)
    print(f"| mean | {mean:.3f} |")
    return mean


def main() -> None:
    args = parse_args()
    torch.set_num_threads(args.threads)
    trainer, tasks, train_s = trained(args)
    if args.mirror:  # trained as configured, scored on the mirror images
        tasks = [dataclasses.replace(task.flip_lr(), name=f"{task.name} (mirrored)") for task in tasks]
    # thinking.rewards overrides (e.g. thinking.rewards.fruit=-1.0) act inside the imagination, as in evaluate
    thinking = dataclasses.replace(trainer.thinking, mode=trainer.thinking.train_mode, blank=args.blank)
    trials = {
        task.name: [
            round(r, 3)
            for r in evaluate(trainer.agent, trainer.env_cfg, thinking, args.envs, seed=1, task=task)["trial_reward"]
        ]
        for task in tasks
    }
    mean = print_table(trials)
    summary = {
        "episodes": 0 if args.agent else args.episodes,
        "train_s": round(train_s, 1),
        "s_per_episode": round(train_s / max(args.episodes, 1), 3) if not args.agent else None,
        "mean": round(mean, 3),
        "rewards": {name: by_trial[-1] for name, by_trial in trials.items()},
        "trials": trials,
    }
    print(json.dumps(summary | {k: getattr(args, k) for k in ("blank", "mirror", "task", "overrides")}))


def _trials(cfg) -> int:
    return cfg.thinking.n_thinking_trials + 1 if cfg.thinking.train_mode != "none" else 1


def _specs():
    from obelisk.env import GridWorldEnv
    from obelisk.tasks import test_task

    probe = GridWorldEnv([test_task()])
    return probe.observation_spec, probe.action_spec


if __name__ == "__main__":
    main()

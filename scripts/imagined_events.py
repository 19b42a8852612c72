"""Which imagined event does the real trial use? One benchmark family's split, the real trial after
simulator thinking, blank thinking and no thinking, after a decoy (simulator thinking from another map
of the split), and after simulator thinking with each reward event worth 0 inside the imagination alone
(the real trial keeps every reward), then one JSON line.

    python scripts/imagined_events.py [--family barricade] [hydra overrides: eval.agent_checkpoint=<agent.pt>
        eval.n_envs=1000 benchmark.split=test ...]

The benchmark's causal test moves the family's key event only. Where simulator thinking beats the controls
and that test is flat, an event whose imagined reward the real trial reads drops the real trial back
toward the controls when it is set to 0 here; a decoy that does as well says the gain needs no
knowledge of the map itself. Every condition plays the same envs and seed (``obelisk.episode.evaluate``).
"""

import argparse
import dataclasses
import json
import os

import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.episode import evaluate
from obelisk.evaluate import load_models
from obelisk.schema import ProbesConfig
from obelisk.tasks.families.suite import get_family

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")


def conditions(events: list[str]) -> list[tuple[str, str, bool, bool, dict]]:
    """``(label, imagination, blank, decoy, imagined rewards)``: the benchmark's three, a decoy (each env
    imagines the next map of the split), then each event at 0.

    >>> [c[0] for c in conditions(["fruit", "zombie_touch"])]
    ['simulator', 'blank', 'none', 'decoy', 'fruit=0', 'zombie_touch=0']
    """
    plain = [
        ("simulator", "simulator", False, False, {}),
        ("blank", "simulator", True, False, {}),
        ("none", "none", False, False, {}),
        ("decoy", "simulator", False, True, {}),
    ]
    return plain + [(f"{event}=0", "simulator", False, False, {event: 0.0}) for event in events]


def real_trial(agent, family, maps, condition: tuple, cfg) -> dict:
    """The real trial's reward, its s.e. and the share of envs solved, under ``condition``."""
    _label, mode, blank, decoy, rewards = condition
    plain = OmegaConf.to_object(cfg.thinking)
    thinking = dataclasses.replace(
        plain,
        mode=mode,
        blank=blank,
        probes=ProbesConfig(decoy=decoy),
        rewards={**{k: None for k in plain.rewards}, **rewards},
    )
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    tasks = [m.task for m in maps]
    result = evaluate(agent, env_cfg, thinking, int(cfg.eval.n_envs), int(cfg.seed), task=tasks, family=family)
    return {
        "reward": result["trial_reward"][-1],
        "reward_se": result["trial_reward_se"][-1],
        "solved": result["solved"],
        "n_envs": result["n_envs"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--family", default="barricade")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose("config", overrides=["thinking=simulator", "run_dir=unused", *args.overrides])
    agent, _ = load_models(cfg, need_worldmodel=False)
    family = get_family(args.family)
    maps = family.split(cfg.benchmark.split, int(cfg.benchmark.map_seed))
    rows = {}
    print(f"{'condition':<28}{'reward':>9}{'s.e.':>7}{'solved':>8}")
    for condition in conditions([k for k, v in cfg.env.rewards.items() if v]):
        rows[condition[0]] = r = real_trial(agent, family, maps, condition, cfg)
        print(f"{condition[0]:<28}{r['reward']:>9.2f}{r['reward_se']:>7.2f}{r['solved']:>8.3f}")
    print(
        json.dumps(
            {
                "agent": cfg.eval.agent_checkpoint,
                "family": family.name,
                "split": cfg.benchmark.split,
                "n_envs": int(cfg.eval.n_envs),
                "real_trial": rows,
            }
        )
    )


if __name__ == "__main__":
    main()

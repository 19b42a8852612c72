"""Which imagined event or cell does the real trial use? One benchmark family's split (or the test task),
the real trial after simulator thinking, blank thinking and no thinking, after a decoy (simulator thinking
from another map of the split), after simulator thinking with each reward event worth 0 inside the
imagination alone (the real trial keeps every reward), and after simulator thinking with each kind of cell
on the maps shown empty inside the imagination alone (``thinking.probes.hide``); then one JSON line.

    python scripts/imagined_events.py [--family barricade|test] [hydra overrides: eval.agent_checkpoint=<agent.pt>
        eval.n_envs=1000 benchmark.split=test ...]

The benchmark's causal test moves the family's key event only. Where simulator thinking beats the controls
and that test is flat, an event whose imagined reward the real trial reads drops the real trial back
toward the controls when it is set to 0 here, and so does a cell whose sight it reads when it is hidden;
a decoy that does as well says the gain needs no knowledge of the map itself. ``--family test`` plays the
test task, flipped at random as in the paper, with no decoy (it is one map) and the real trial's P(door) in
the ``solved`` column. Every condition plays the same envs and seed (``obelisk.episode.evaluate``).
"""

import argparse
import dataclasses
import json
import os
from typing import NamedTuple

import torch
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.episode import evaluate
from obelisk.evaluate import load_models
from obelisk.schema import ProbesConfig
from obelisk.tasks import test_task
from obelisk.tasks.families.suite import get_family

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")
TEST = "test"  # --family test: the paper's test task


class Condition(NamedTuple):
    label: str
    mode: str  # thinking.mode
    blank: bool
    decoy: bool
    rewards: dict  # imagined rewards changed from the env's
    hide: tuple = ()  # cells shown empty while thinking


def conditions(events: list[str], cells: list[str], decoy: bool = True) -> list[Condition]:
    """The benchmark's three, a decoy (each env imagines the next map of the split; only with ``decoy``),
    then each event at 0, then each cell hidden.

    >>> [c.label for c in conditions(["fruit", "zombie_touch"], ["zombie"], decoy=False)]
    ['simulator', 'blank', 'none', 'fruit=0', 'zombie_touch=0', 'hidden=zombie']
    """
    plain = [
        Condition("simulator", "simulator", False, False, {}),
        Condition("blank", "simulator", True, False, {}),
        Condition("none", "none", False, False, {}),
    ] + ([Condition("decoy", "simulator", False, True, {})] if decoy else [])
    zeroed = [Condition(f"{event}=0", "simulator", False, False, {event: 0.0}) for event in events]
    return plain + zeroed + [Condition(f"hidden={cell}", "simulator", False, False, {}, (cell,)) for cell in cells]


def real_trial(agent, family, tasks, condition: Condition, cfg) -> dict:
    """The real trial's reward, its s.e. and the share of envs solved (the test task: its door open),
    under ``condition``."""
    plain = OmegaConf.to_object(cfg.thinking)
    thinking = dataclasses.replace(
        plain,
        mode=condition.mode,
        blank=condition.blank,
        probes=ProbesConfig(decoy=condition.decoy, hide=list(condition.hide)),
        rewards={**{k: None for k in plain.rewards}, **condition.rewards},
    )
    env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
    result = evaluate(agent, env_cfg, thinking, int(cfg.eval.n_envs), int(cfg.seed), task=tasks, family=family)
    return {
        "reward": result["trial_reward"][-1],
        "reward_se": result["trial_reward_se"][-1],
        "solved": result["solved"] if family is not None else result["door_open"][-1],
        "n_envs": result["n_envs"],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--family", default="barricade", help=f"a benchmark family, or {TEST!r}: the test task")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose("config", overrides=["thinking=simulator", "run_dir=unused", *args.overrides])
    agent, _ = load_models(cfg, need_worldmodel=False)
    try:
        family = None if args.family == TEST else get_family(args.family)
    except ValueError as err:  # an unknown family: one line, naming it
        parser.error(str(err))
    tasks = (
        [test_task()]
        if family is None
        else [m.task for m in family.split(cfg.benchmark.split, int(cfg.benchmark.map_seed))]
    )
    cells = sorted(set().union(*(t.elements() for t in tasks)) - {"agent"})
    rows = {}
    print(f"{'condition':<28}{'reward':>9}{'s.e.':>7}{'solved':>8}")
    for condition in conditions([k for k, v in cfg.env.rewards.items() if v], cells, decoy=family is not None):
        rows[condition.label] = r = real_trial(agent, family, tasks, condition, cfg)
        print(f"{condition.label:<28}{r['reward']:>9.2f}{r['reward_se']:>7.2f}{r['solved']:>8.3f}")
    print(
        json.dumps(
            {
                "agent": cfg.eval.agent_checkpoint,
                "family": args.family,
                "split": cfg.benchmark.split if family is not None else TEST,
                "n_envs": int(cfg.eval.n_envs),
                "real_trial": rows,
            }
        )
    )


if __name__ == "__main__":
    main()

"""Does the agent use an imagined taste on orchards it never saw? Drawn fruit maps, each fruit and poison.

Each map is an orchard of ``obelisk.tasks.orchards`` (2 to 8 fruit trees and 0 to 6 stones on random
cells), drawn from ``--map-seed``, not the training pool's stream. All are played twice: as fruit (a
fruit pays 1) and as poison (it costs 1), the same observations either way, so only tasting tells
them apart, and an imagined trial tastes for free. An agent that uses what it imagined eats less of
the poison after simulator thinking than after blank, blind or no thinking, and no less of the fruit.
For each twin it prints the real-trial reward under each condition, the thinking value (simulator
minus the better of blank and none, with its standard error) and the strict value (minus the best of
blank, blind and none), then each trial's reward after simulator thinking
(how often the imagined trials taste), then the causal test, then one JSON line. The causal test plays
simulator thinking with a fruit's worth inside the imagination alone set to +1, 0 and -1, on both twins,
and prints the fruit eaten in the real trial (its reward over the twin's worth): an agent that eats by
what it imagined eats most at +1 and least at -1, whatever the fruit is really worth. An agent trained with
``curriculum.fresh_kind=orchard_twins`` draws orchards of this kind, so for it these are new layouts of
a trained kind; ``scripts/lookalike_transfer.py`` holds hand-drawn maps of no training set. A pool of
``seed=S`` draws its orchards from the stream of ``--map-seed S``, so the probe's seed must not be the
training run's: the probe refuses the seed the agent's manifest names (``tests/test_research_recipes.py``
checks seeds 0 and 2 against ``--map-seed 1``).

``--kind`` draws fruit rooms of ``obelisk.tasks.rooms`` instead (``doorstep``, ``porous``, ``one_door`` or
``reach``), or strip rooms of ``obelisk.tasks.strips`` (``strip``: rooms behind a wall across the map;
``doorstep_strip``: the same with the agent on the fruit room's doorstep; ``porous_strip``: that with
the fruit room's front diggable cell by cell at even odds),
each played as both twins in the same way: their trees are reached only by digging in, so the taste is
had only by acting through a door. Rooms have few layouts, so a room probe's maps are mostly layouts an
agent trained on ``curriculum.fresh_kind=orchard_room_twins`` has drawn; what it never saw is which twin
a map is, and each is played as both.

    python scripts/unseen_orchards.py --agent <agent.pt> --envs 1000 [--maps 50] [--map-seed 1] \
        [--kind doorstep|reach|strip|doorstep_strip|porous_strip]
"""

import argparse
import dataclasses
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from lookalike_transfer import HEADER, real_trial, row  # noqa: E402  simulator, blank, blind and none

from obelisk.agent.checkpoint import load_agent  # noqa: E402
from obelisk.env import GridWorldEnv  # noqa: E402
from obelisk.episode import evaluate  # noqa: E402
from obelisk.schema import ThinkingConfig  # noqa: E402
from obelisk.tasks import Task, test_task  # noqa: E402
from obelisk.tasks.orchards import STRIP_KINDS, orchard_twins  # noqa: E402
from obelisk.tasks.rooms import ROOM_KINDS, fruit_rooms  # noqa: E402
from obelisk.tasks.strips import strip_rooms  # noqa: E402

TWINS = {"fruit": 1.0, "poison": -1.0}
IMAGINED_WORTHS = (1.0, 0.0, -1.0)  # a fruit's worth inside the imagination, in the causal test


KINDS = ("orchard", *(kind for kind in ROOM_KINDS if kind != "door_rows"), *STRIP_KINDS)


def maps(n: int, seed: int, twin: str, kind: str = "orchard") -> list[Task]:
    """``n`` drawn orchards or fruit rooms of ``kind`` (deterministic given ``seed``), all as the ``twin``
    (fruit or poison)."""
    generator = torch.Generator().manual_seed(seed)
    if kind == "orchard":
        drawn = orchard_twins(n, generator)
    elif kind in STRIP_KINDS:
        drawn = strip_rooms(n, generator, "strip", *STRIP_KINDS[kind])
    else:
        drawn = fruit_rooms(n, generator, kind=kind)
    return [dataclasses.replace(t, fruit_scale=TWINS[twin], name=f"{t.name}/{twin}") for t in drawn]


def check_map_seed(map_seed: int, manifest: dict, agent: str) -> None:
    """Refuse the map stream the agent's training pool drew its orchards from: ``seed=S`` draws
    ``--map-seed S``'s."""
    if str(manifest.get("seed")) == str(map_seed):
        drew = f"the stream {agent}'s training pool drew (seed={map_seed})"
        raise SystemExit(f"--map-seed {map_seed} is {drew}; choose another")


def causal(agent, tasks: list[Task], worth: float, n_envs: int, seed: int) -> dict[str, dict]:
    """Fruit eaten in the real trial (and its s.e.) after simulator thinking in which a fruit is worth
    each of ``IMAGINED_WORTHS``; ``tasks`` are all of one twin, whose fruit is really worth ``worth``.

    The imagination pays a fruit ``thinking.rewards.fruit`` times the task's ``fruit_scale``, so the
    reward asked for is the imagined worth over the twin's."""
    out = {}
    for imagined in IMAGINED_WORTHS:
        rewards = {name: None for name in ThinkingConfig().rewards} | {"fruit": imagined / worth}
        result = evaluate(agent, {}, ThinkingConfig(mode="simulator", rewards=rewards), n_envs, seed, task=tasks)
        eaten = result["trial_reward"][-1] / worth
        out[str(imagined)] = {"eaten": round(eaten, 4), "se": round(result["trial_reward_se"][-1] / abs(worth), 4)}
    return out


def probe_parser(description: str) -> argparse.ArgumentParser:
    """The options every twin probe takes: the agent, the envs, the maps and their stream, the seed."""
    parser = argparse.ArgumentParser(description=description)
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--maps", type=int, default=50)
    parser.add_argument("--map-seed", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    return parser


def probe_agent(args: argparse.Namespace):
    """The agent of ``--agent``, refused where its training pool drew the probe's map stream."""
    torch.set_num_threads(args.threads)
    probe = GridWorldEnv([test_task()])
    agent, manifest = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    check_map_seed(args.map_seed, manifest, args.agent)
    return agent


def report(agent, twins: dict[str, list[Task]], causal_of, title: str, args: argparse.Namespace) -> dict:
    """Print and return each twin's real-trial table, its trials after simulator thinking, then its causal
    test (``causal_of(twin, tasks)``, a table whose first column is the causal test's ``title``)."""
    rows, width = {}, max(map(len, twins)) + 2
    print(f"{'twin':<{width}}{HEADER}")
    for twin, tasks in twins.items():
        rows[twin] = r = real_trial(agent, tasks, args.envs, args.seed)
        print(row(f"{twin:<{width}}", r))
    print("\nafter simulator thinking, reward: trials 1 / 2 / 3 / real")
    for twin, r in rows.items():
        print(f"{twin:<{width}}{' / '.join(f'{v:.3f}' for v in r['simulator']['trials'])}")
    print(f"\ncausal test: {title}")
    for twin, tasks in twins.items():
        rows[twin]["causal"] = table = causal_of(twin, tasks)
        print(f"{twin:<{width}}" + " / ".join(_cell(*entry.values()) for entry in table.values()))
    return rows


def _cell(value: float, se: float) -> str:
    """A causal test's entry (fruit eaten, or a reward) and its standard error."""
    return f"{value:.3f} ({se:.3f})"


def main() -> None:
    parser = probe_parser(__doc__.splitlines()[0])
    parser.add_argument("--kind", choices=KINDS, default="orchard")
    args = parser.parse_args()
    agent = probe_agent(args)
    twins = {twin: maps(args.maps, args.map_seed, twin, args.kind) for twin in TWINS}
    title = "fruit eaten in the real trial, imagined worth " + " / ".join(map(str, IMAGINED_WORTHS))
    rows = report(
        agent, twins, lambda twin, tasks: causal(agent, tasks, TWINS[twin], args.envs, args.seed), title, args
    )
    header = {"agent": args.agent, "maps": args.maps, "map_seed": args.map_seed, "kind": args.kind, "envs": args.envs}
    print(json.dumps(header | rows))


if __name__ == "__main__":
    main()

"""Does the agent dig into rooms it never saw? Fruit trees behind a diggable door, on new maps.

Each map is a fruit room (``obelisk.tasks.rooms``): one walled room in a random corner, full of
fruit trees, its one door diggable; the agent and one or two killers stand on random open cells,
and nothing else is on the map. The trees are reached only by digging the door with a killer: the
skill of the starting task ``dig_to_trees``, on layouts of no fixed training set (an agent trained
with ``curriculum.fresh_kind=fruit_rooms`` draws rooms of this kind, from its own generator's
stream, so for it they are new layouts of a trained kind). ``--kind`` plays another kind of room
(``obelisk.tasks.rooms.ROOM_KINDS``): ``porous`` (each wall cell a door at even odds, two to four
killers), ``doorstep`` (porous, the agent beside a door and its killers beside it) or ``door_rows``
(``dig_to_trees`` drawn anew), the kinds ``curriculum.fresh_kind=porous_rooms``, ``doorstep_rooms`` and
``door_rows`` train on. For each thinking condition the script prints
each trial's mean reward (the harvest) with the real trial's standard error, and the chance level: one
trial of uniformly random actions on the same envs (``random_policy_harvest``); then one JSON line.

    python scripts/unseen_rooms.py --agent <agent.pt> --envs 1000 [--maps 50] [--map-seed 1] [--kind one_door]
"""

import argparse
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from lookalike_transfer import CONDITIONS  # noqa: E402  simulator, blank and no thinking

from obelisk.agent.checkpoint import load_agent  # noqa: E402
from obelisk.env import GridWorldEnv  # noqa: E402
from obelisk.episode import evaluate  # noqa: E402
from obelisk.tasks import Task, test_task  # noqa: E402
from obelisk.tasks.rooms import ROOM_KINDS, fruit_rooms  # noqa: E402


def maps(n: int, seed: int, kind: str = "one_door") -> list[Task]:
    """``n`` distinct fruit rooms of ``kind`` (``obelisk.tasks.rooms``), deterministic given ``seed``."""
    return fruit_rooms(n, torch.Generator().manual_seed(seed), kind=kind)


def random_policy_harvest(tasks: list[Task], envs: int, seed: int, steps: int = 30) -> tuple[float, float]:
    """The mean reward and its standard error of one ``steps``-step trial of uniformly random actions,
    on ``envs // len(tasks)`` copies of each task: how often digging in is found by chance."""
    env = GridWorldEnv(tasks, replicas=max(1, envs // len(tasks)), seed=seed)
    env.reset()
    n, actions = env.batch_size[0], torch.Generator().manual_seed(seed)
    total = torch.zeros(n)
    for _ in range(steps):
        total += env.advance(torch.randint(env.action_spec.n, (n,), generator=actions)).view(-1)
    return float(total.mean()), float(total.std() / n**0.5)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--maps", type=int, default=50)
    parser.add_argument("--map-seed", type=int, default=1)
    parser.add_argument("--kind", choices=ROOM_KINDS, default="one_door", help="the kind of room")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    tasks, rows = maps(args.maps, args.map_seed, args.kind), {}
    print("| thinking | reward: trials 1 / 2 / 3 / real | real s.e. |\n|---|---|---|")
    for name, thinking in CONDITIONS.items():
        result = evaluate(agent, {}, thinking, args.envs, args.seed, task=tasks)
        rewards, se = result["trial_reward"], result["trial_reward_se"][-1]
        rows[name] = {"trial_reward": rewards, "real_se": se}
        print(f"| {name} | {' / '.join(f'{r:.3f}' for r in rewards)} | {se:.3f} |")
    chance, chance_se = random_policy_harvest(tasks, args.envs, args.seed)
    rows["random_policy"] = {"trial_reward": [chance], "real_se": chance_se}
    print(f"| random actions (one trial) | {chance:.3f} | {chance_se:.3f} |")
    print(
        json.dumps(
            {
                "agent": args.agent,
                "maps": args.maps,
                "map_seed": args.map_seed,
                "kind": args.kind,
                "envs": args.envs,
                **rows,
            }
        )
    )


if __name__ == "__main__":
    main()

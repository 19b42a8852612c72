"""Does the agent dig into rooms it never saw? Fruit trees behind a diggable door, on new maps.

Each map is one walled room in a random corner (the curriculum generator's room shapes and doors),
full of fruit trees, its one door diggable; the agent and one or two killers stand on random open
cells. Nothing else is on the map, so the trees are reached only by digging the door with a killer:
the skill of the starting task ``dig_to_trees`` (doors on the map's edge rows), on layouts of no
training set. No zombie, angel, cow or pickable: no benchmark family's combination, and no
benchmark map. For each thinking condition the script prints each trial's mean reward (the
harvest) with the real trial's standard error, then one JSON line.

    python scripts/unseen_rooms.py --agent <agent.pt> --envs 1000 [--maps 50] [--map-seed 1]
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
from obelisk.env import cells as C  # noqa: E402
from obelisk.episode import evaluate  # noqa: E402
from obelisk.tasks import Task, test_task  # noqa: E402
from obelisk.tasks.generate import CORNER_ROOMS  # noqa: E402


def room_map(generator: torch.Generator, name: str) -> Task:
    """One map: a corner room of fruit trees behind a diggable door; the agent and 1-2 killers outside."""
    corner = int(torch.randint(CORNER_ROOMS.shape[0], (1,), generator=generator))
    shape = int(torch.randint(CORNER_ROOMS.shape[1], (1,), generator=generator))
    wall, interior, door = CORNER_ROOMS[corner, shape]
    grid = torch.zeros(C.N_CELLS, dtype=torch.uint8)
    grid[wall], grid[interior], grid[door] = C.STONE, C.TREE, C.DIGGABLE
    open_cells = (~(wall | interior | door)).nonzero().squeeze(1)
    n_killers = 1 + int(torch.randint(2, (1,), generator=generator))
    cells = open_cells[torch.randperm(len(open_cells), generator=generator)[: 1 + n_killers]]
    grid[cells[0]], grid[cells[1:]] = C.AGENT, C.KILLER
    rows = tuple(tuple(int(v) for v in row) for row in grid.view(C.SIZE, C.SIZE))
    return Task(rows, name=name)


def maps(n: int, seed: int) -> list[Task]:
    """``n`` distinct room maps, deterministic given ``seed``.

    >>> tasks = maps(3, seed=1)
    >>> elements = {"agent", "stone", "diggable", "fruit_tree", "killer"}
    >>> [t.name for t in tasks], all(t.elements() == elements for t in tasks)
    (['room0', 'room1', 'room2'], True)
    """
    generator, tasks, seen = torch.Generator().manual_seed(seed), [], set()
    while len(tasks) < n:
        task = room_map(generator, f"room{len(tasks)}")
        if task.rows not in seen:
            seen.add(task.rows)
            tasks.append(task)
    return tasks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--agent", default="checkpoints/cpu/agent.pt")
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--maps", type=int, default=50)
    parser.add_argument("--map-seed", type=int, default=1)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    probe = GridWorldEnv([test_task()])
    agent, _ = load_agent(args.agent, probe.observation_spec, probe.action_spec)
    tasks, rows = maps(args.maps, args.map_seed), {}
    print("| thinking | reward: trials 1 / 2 / 3 / real | real s.e. |\n|---|---|---|")
    for name, thinking in CONDITIONS.items():
        result = evaluate(agent, {}, thinking, args.envs, args.seed, task=tasks)
        rewards, se = result["trial_reward"], result["trial_reward_se"][-1]
        rows[name] = {"trial_reward": rewards, "real_se": se}
        print(f"| {name} | {' / '.join(f'{r:.3f}' for r in rewards)} | {se:.3f} |")
    print(json.dumps({"agent": args.agent, "maps": args.maps, "map_seed": args.map_seed, "envs": args.envs, **rows}))


if __name__ == "__main__":
    main()

"""What simple scripted strategies earn on a map, under the real random dynamics.

A map is only a fair test of thinking if its intended solution is worth finding: on the
test task, digging the angels' door must beat hiding from the zombies, spending the killer
on a zombie, and digging the cow door. Each family below is a short plan (walk with a
shortest-path table, pick, dig) that ends by standing on a final cell; every reachable
final cell is tried and the best one is reported, with its mean trial reward over
``--envs`` envs and the standard error.

    python scripts/test_task_strategies.py                      # the test task
    python scripts/test_task_strategies.py --task-file docs/tasks/test_v1.txt --envs 2000

Families: ``stay`` (walk to a cell, stay), ``kill`` (pick the killer, walk, drop it on the
first zombie next to you), ``angel_door`` and ``cow_door`` (open the door of the room
holding angels / a cow: dig it with the killer, or pick it if it is pickable; walk, stay).
The last line is JSON.
"""

import argparse
import json
from collections import deque
from dataclasses import asdict, replace

import torch

from obelisk.env import cells as C
from obelisk.env import randomness, rules
from obelisk.env.rules import Dynamics, Rewards, World
from obelisk.tasks.library import starting_tasks
from obelisk.tasks.task import load_task_file, test_task

STEPS = ((-1, 0), (1, 0), (0, -1), (0, 1))  # the move actions 1-4; drops are 5-8
WALLS = (C.STONE, C.DIGGABLE, C.PICKABLE, C.TREE, C.EMPTY_TREE)


def neighbours(cell: int):
    r, c = divmod(cell, C.SIZE)
    for k, (dr, dc) in enumerate(STEPS):
        if 0 <= r + dr < C.SIZE and 0 <= c + dc < C.SIZE:
            yield k, (r + dr) * C.SIZE + c + dc


def walk_table(rows, goals: set[int], drop_into: int | None = None) -> tuple[torch.Tensor, set[int]]:
    """``[81]`` action from each cell on a shortest static path into ``goals`` (0 once there,
    or the drop towards ``drop_into``), and the cells that reach them. Mobs are ignored: a
    blocked move is retried."""
    open_cell = lambda i: rows[i // C.SIZE][i % C.SIZE] not in WALLS  # noqa: E731
    goals = {g for g in goals if open_cell(g) or rows[g // C.SIZE][g % C.SIZE] in (C.KILLER, C.PICKABLE)}
    dist, queue = {g: 0 for g in goals}, deque(goals)
    while queue:
        cell = queue.popleft()
        for _, nxt in neighbours(cell):
            if nxt not in dist and open_cell(nxt):
                dist[nxt] = dist[cell] + 1
                queue.append(nxt)
    table = torch.zeros(C.N_CELLS, dtype=torch.long)
    for cell in range(C.N_CELLS):
        if cell in goals:
            towards = [k for k, n in neighbours(cell) if n == drop_into]
            table[cell] = 5 + towards[0] if towards else 0
        elif any(n in dist for _, n in neighbours(cell)):  # also out of a picked door's cell
            table[cell] = 1 + min((dist.get(n, 999), k) for k, n in neighbours(cell))[1]
    return table, set(dist)


def kill_actions(grid: torch.Tensor, position: torch.Tensor, carried: torch.Tensor) -> torch.Tensor:
    """``[B]`` drop action onto the first zombie next to the agent while it holds a killer, else -1."""
    flat = torch.nn.functional.pad(grid.reshape(-1, C.SIZE, C.SIZE), (1, 1, 1, 1), value=C.STONE)
    r, c = position // C.SIZE + 1, position % C.SIZE + 1
    out, envs = torch.full_like(position, -1), torch.arange(len(r), device=r.device)
    for k, (dr, dc) in reversed(list(enumerate(STEPS))):
        hit = (flat[envs, r + dr, c + dc] == C.ZOMBIE) & (carried == C.KILLER)
        out = torch.where(hit, 5 + k, out)
    return out


def run_plan(rows, phases, final: int, kill: bool, envs: int, seed: int, rewards, dynamics):
    """Mean and s.e. of one trial's reward under a plan: ``phases`` is a list of
    ``(goal cells, cell to dig or None)``, then walk to ``final`` and stay."""
    tables = [walk_table(rows, goals, dig) for goals, dig in phases] + [walk_table(rows, {final})]
    tables = torch.stack([t for t, _ in tables])
    dig_cells = [dig for _, dig in phases]
    goal_sets = [goals for goals, _ in phases]
    grid = torch.tensor(rows, dtype=torch.uint8).expand(envs, -1, -1).clone()
    world = World(grid, torch.zeros(envs, dtype=torch.uint8), torch.zeros_like(grid))
    phase = torch.zeros(envs, dtype=torch.long)
    generator, total = randomness.make_generator("cpu", seed), torch.zeros(envs)  # a CPU scoring run
    for _ in range(30):
        position = rules.agent_position(world.grid)
        flat = world.grid.reshape(envs, -1)
        for k, (goals, dig) in enumerate(zip(goal_sets, dig_cells)):  # advance finished phases
            if dig is not None:
                done = flat[:, dig] != C.DIGGABLE
            else:
                done = torch.isin(position, torch.tensor(sorted(goals)))
            phase = torch.where((phase == k) & done, phase + 1, phase)
        action = tables[phase, position]
        if kill:
            drop = kill_actions(world.grid, position, world.carried)
            action = torch.where(drop >= 0, drop, action)
        world, reward = rules.step(world, action, rules.sample_draws(generator, envs), rewards, dynamics)
        total += reward
    return total.mean().item(), (total.std() / envs**0.5).item()


def door_of(rows, mob: int) -> int | None:
    """The diggable or pickable cell next to the room that holds ``mob`` (flood fill from a mob)."""
    cells = [i for i in range(C.N_CELLS) if rows[i // C.SIZE][i % C.SIZE] == mob]
    if not cells:
        return None
    seen, queue = {cells[0]}, deque(cells[:1])
    while queue:
        cell = queue.popleft()
        for _, nxt in neighbours(cell):
            code = rows[nxt // C.SIZE][nxt % C.SIZE]
            if code in (C.DIGGABLE, C.PICKABLE):
                return nxt
            if nxt not in seen and code not in WALLS:
                seen.add(nxt)
                queue.append(nxt)
    return None


def families(rows):
    """``name -> (phases, kill)``. The agent picks a block by walking onto it: the killer, or
    a pickable door (opened so); a diggable door is dug with the killer."""
    killer = [i for i in range(C.N_CELLS) if rows[i // C.SIZE][i % C.SIZE] == C.KILLER]
    pick = [({killer[0]}, None)] if killer else []
    out = {"stay": ([], False)}
    if pick:
        out["kill"] = (pick, True)
    for name, mob in (("angel_door", C.ANGEL), ("cow_door", C.COW)):
        door = door_of(rows, mob)
        if door is not None and rows[door // C.SIZE][door % C.SIZE] == C.PICKABLE:
            out[name] = ([({door}, None)], False)
        elif door is not None and pick:
            out[name] = (pick + [({n for _, n in neighbours(door)}, door)], False)
    return out


def best_final_cell(
    rows, phases, kill: bool, envs: int, seed: int, rewards=Rewards(), dynamics=Dynamics()
) -> tuple[int, dict]:
    """The reachable final cell with the best mean trial reward, and every cell's (mean, s.e.)."""
    start = [i for i in range(C.N_CELLS) if rows[i // C.SIZE][i % C.SIZE] == C.AGENT][0]
    _, reachable = walk_table(rows, {start})
    scores = {cell: run_plan(rows, phases, cell, kill, envs, seed, rewards, dynamics) for cell in sorted(reachable)}
    return max(scores, key=lambda cell: scores[cell][0]), scores


def task_rewards(task, rewards: Rewards = Rewards()) -> Rewards:
    """The rewards ``task`` gives: its fruit and angel-kill scales, then its reward scale.

    >>> from obelisk.tasks.library import starting_tasks
    >>> task_rewards(starting_tasks(["free_the_angels_open_cursed"])[0]).zombie_killed_by_angel
    -4.0
    """
    scaled = replace(
        rewards,
        fruit=rewards.fruit * task.fruit_scale,
        zombie_killed_by_angel=rewards.zombie_killed_by_angel * task.angel_kill_scale,
    )
    return Rewards(**{k: v * task.reward_scale for k, v in asdict(scaled).items()})


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--task-file", help="an ASCII map (default: the test task)")
    parser.add_argument("--task", help="a starting task of obelisk/tasks/library.py, by name")
    parser.add_argument("--envs", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    try:
        task = load_task_file(args.task_file) if args.task_file else test_task()
        task = starting_tasks([args.task])[0] if args.task else task
    except ValueError as err:  # a bad map or name: one line, naming it
        parser.error(str(err))
    rows = [list(row) for row in task.rows]
    results = {}
    print(f"{'family':<12} {'best final cell':>15} {'mean':>8} {'s.e.':>6}")
    for name, (phases, kill) in families(rows).items():
        best, scores = best_final_cell(rows, phases, kill, args.envs, args.seed, task_rewards(task))
        mean, se = scores[best]
        results[name] = {"mean": round(mean, 3), "se": round(se, 3), "final_cell": divmod(best, C.SIZE)}
        print(f"{name:<12} {str(divmod(best, C.SIZE)):>15} {mean:8.2f} {se:6.2f}")
    print(json.dumps({"task": task.name, "envs": args.envs, "families": results}))

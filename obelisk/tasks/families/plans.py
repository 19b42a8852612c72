"""Scripted plans, scored under the real random dynamics, many maps and plans in one batch.

A plan is a few phases, then a final cell. A phase walks (a shortest static path; mobs are
ignored and a blocked move is retried) into one of its goal cells (a pickable block or a
killer there is picked on arrival), and, if it names a ``drop`` cell, drops the carried block
onto it from a neighbour: a killer digs or kills what is there, another block is placed. The
plan then walks to its final cell and stays, with reflexes: a carried killer is dropped on a
neighbour whose code is in ``kill``, and with ``harvest`` a neighbouring fruit tree is
harvested. Where a plan leaves its final cell open (``finals=None``), every cell it can
reach is tried on a few replicas and the best one is scored anew on fresh draws.

The paths of each phase are planned on the map as the earlier phases leave it (a picked
block is gone, a dug door is open, a dropped block stands), so a plan enters a room it opened.
The executor is batched like the rules: per env a phase index and table lookups, no Python
branch on one env's value.
"""

import functools
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass

import torch

from obelisk.env import cells as C
from obelisk.env import rules
from obelisk.env.rules import Dynamics, Rewards, World
from obelisk.env.tables import DIRECTIONS

PASSABLE = (C.EMPTY, C.AGENT, C.ZOMBIE, C.COW, C.ANGEL)  # mobs move: a path may cross their cells
PICKED = (C.PICKABLE, C.KILLER)
Rows = Sequence[Sequence[int]]  # a map: 9 rows of 9 cell codes
REWARDS, DYNAMICS = Rewards(), Dynamics()  # the real rules' defaults


@dataclass(frozen=True)
class Phase:
    goals: frozenset  # in-env cells (row * 9 + col) to walk into
    drop: int | None = None  # then drop the carried block onto this cell (goals: its neighbours)


@dataclass(frozen=True)
class Plan:
    phases: tuple = ()
    finals: tuple | None = None  # final cells to try; None: every reachable cell
    kill: tuple = ()  # codes a carried killer is dropped on, in the final phase
    harvest: bool = False  # harvest neighbouring fruit trees in the final phase


def cell(r: int, c: int) -> int:
    return r * C.SIZE + c


def neighbours(i: int) -> Iterator[tuple[int, int]]:
    """``(direction k, cell)`` of the in-grid neighbours of cell ``i`` (directions as ``DIRECTIONS``)."""
    r, c = divmod(i, C.SIZE)
    for k, (dr, dc) in enumerate(DIRECTIONS):
        if 0 <= r + dr < C.SIZE and 0 <= c + dc < C.SIZE:
            yield k, cell(r + dr, c + dc)


def distances(rows: Rows, goals: Iterable[int]) -> dict:
    """Static walking distance to the nearest goal from every cell that reaches one."""

    def code(i: int) -> str:
        return rows[i // C.SIZE][i % C.SIZE]

    goals = {g for g in goals if code(g) in PASSABLE + PICKED}
    dist, queue = {g: 0 for g in goals}, deque(sorted(goals))
    while queue:
        here = queue.popleft()
        for _, nxt in neighbours(here):
            if nxt not in dist and code(nxt) in PASSABLE:
                dist[nxt] = dist[here] + 1
                queue.append(nxt)
    return dist


def walk_table(rows: Rows, goals: Iterable[int], drop: int | None = None) -> list[int]:
    """``[81]`` action per cell: a step on a shortest path into ``goals``; at a goal, the drop
    towards ``drop`` (else a no-op)."""
    dist, table = distances(rows, goals), [0] * C.N_CELLS
    for i in range(C.N_CELLS):
        if i in goals:
            table[i] = next((5 + k for k, n in neighbours(i) if n == drop), 0)
        else:
            steps = [(dist[n], k) for k, n in neighbours(i) if n in dist]
            table[i] = 1 + min(steps)[1] if steps else 0
    return table


def after(rows: Rows, phases: Sequence[Phase]) -> tuple[list, int]:
    """The static map (list of lists) and the carried code once ``phases`` are done (the
    agent's start cell counts as empty: it has left it)."""
    rows, carried = [[C.EMPTY if v == C.AGENT else v for v in row] for row in rows], C.EMPTY
    for phase in phases:
        if phase.drop is None:
            for g in phase.goals:
                r, c = divmod(g, C.SIZE)
                if rows[r][c] in PICKED and carried == C.EMPTY:
                    carried, rows[r][c] = rows[r][c], C.EMPTY
        else:
            r, c = divmod(phase.drop, C.SIZE)
            if carried == C.KILLER and rows[r][c] in C.KILLABLE:
                rows[r][c] = C.EMPTY
            elif rows[r][c] == C.EMPTY:
                rows[r][c] = carried
            carried = C.EMPTY
    return rows, carried


def drop_phase(rows: Rows, target: int) -> Phase:
    """Drop the carried block onto ``target`` from any open neighbour."""
    return Phase(frozenset(n for _, n in neighbours(target) if rows[n // C.SIZE][n % C.SIZE] in PASSABLE), target)


def reachable(rows: Rows, phases: Sequence[Phase]) -> list[int]:
    """Cells the agent can walk to once ``phases`` are done (from the last phase's goals, or its start)."""
    static, _ = after(rows, phases)
    start = (
        set(phases[-1].goals) if phases else {i for i in range(C.N_CELLS) if rows[i // C.SIZE][i % C.SIZE] == C.AGENT}
    )
    return sorted(i for i in distances(static, start) if static[i // C.SIZE][i % C.SIZE] in PASSABLE)


@functools.lru_cache(maxsize=4096)
def _phase_tables(rows: tuple, phases: tuple) -> tuple[list, list]:
    """The walk tables and goal masks of ``phases``, each planned on the map the earlier ones leave."""
    tables = [walk_table(after(rows, phases[:k])[0], p.goals, p.drop) for k, p in enumerate(phases)]
    return tables, [[i in p.goals for i in range(C.N_CELLS)] for p in phases]


class Programs:
    """A batch of (map, plan, final cell) programs as tensors, one row per program."""

    def __init__(self, programs: list[tuple]):
        self.depth = depth = max(len(plan.phases) for _, plan, _ in programs) + 1
        tables, goals, is_drop, n_phases, kill, harvest, grids = [], [], [], [], [], [], []
        for rows, plan, final in programs:
            rows = tuple(tuple(row) for row in rows)
            phase_tables, phase_goals = _phase_tables(rows, tuple(plan.phases))
            last = Phase(frozenset({final}))
            pad = depth - len(plan.phases)
            tables.append(phase_tables + [walk_table(after(rows, plan.phases)[0], last.goals)] * pad)
            goals.append(phase_goals + [[i == final for i in range(C.N_CELLS)]] * pad)
            is_drop.append([p.drop is not None for p in plan.phases] + [False] * pad)
            n_phases.append(len(plan.phases))
            kill.append([code in plan.kill for code in range(C.N_CODES)])
            harvest.append(plan.harvest)
            grids.append(rows)
        self.tables, self.goals = torch.tensor(tables), torch.tensor(goals)
        self.is_drop, self.n_phases = torch.tensor(is_drop), torch.tensor(n_phases)
        self.kill, self.harvest = torch.tensor(kill), torch.tensor(harvest)
        self.grids = torch.tensor(grids, dtype=torch.uint8)


def _reflexes(world: World, position, program, final, programs: Programs, action):
    """The final phase's reflexes: harvest a neighbouring fruit tree, drop a killer on a target."""
    padded = torch.nn.functional.pad(world.grid, (1, 1, 1, 1), value=C.STONE)
    rows, cols, envs = position // C.SIZE + 1, position % C.SIZE + 1, torch.arange(len(position))
    for k in reversed(range(len(DIRECTIONS))):  # the lowest direction wins
        dr, dc = DIRECTIONS[k]
        there = padded[envs, rows + dr, cols + dc].long()
        tree = final & programs.harvest[program] & (there == C.TREE)
        hit = final & (world.carried == C.KILLER) & programs.kill[program, there]
        action = torch.where(tree, 1 + k, action)
        action = torch.where(hit, 5 + k, action)
    return action


def run(
    programs: Programs,
    replicas: int,
    seed: int,
    rewards: Rewards = REWARDS,
    dynamics: Dynamics = DYNAMICS,
    steps: int = 30,
) -> tuple[torch.Tensor, World, torch.Tensor]:
    """Play every program ``replicas`` times for one trial: ``[G * replicas]`` total rewards, the
    final world and the program index of each env (env ``i`` plays program ``i // replicas``)."""
    n = programs.grids.shape[0] * replicas
    program = torch.arange(programs.grids.shape[0]).repeat_interleave(replicas)
    grid = programs.grids[program].clone()
    world = World(
        grid, torch.zeros(n, dtype=torch.uint8), (grid == C.EMPTY_TREE).to(torch.uint8) * dynamics.regrow_steps
    )
    phase, total = torch.zeros(n, dtype=torch.long), torch.zeros(n)
    generator = torch.Generator().manual_seed(seed)
    for _ in range(steps):
        position = rules.agent_position(world.grid)
        for _ in range(programs.depth):  # finished phases advance, several in one step if need be
            at = programs.goals[program, phase, position]
            dropped = programs.is_drop[program, phase] & (world.carried == C.EMPTY)
            done = torch.where(programs.is_drop[program, phase], dropped, at)
            phase = phase + (done & (phase < programs.n_phases[program])).long()
        action = programs.tables[program, phase, position]
        final = phase == programs.n_phases[program]
        action = _reflexes(world, position, program, final, programs, action)
        world, reward = rules.step(world, action, rules.sample_draws(generator, n), rewards, dynamics)
        total += reward
    return total, world, program


def _best_finals(maps, plans, search_replicas: int, seed: int, rewards, dynamics) -> dict:
    """``(map index, plan name) -> final cell``: the declared one, or the best reachable one
    on ``search_replicas`` replicas."""
    chosen, search = {}, []
    for i, (rows, named) in enumerate(zip(maps, plans)):
        for name, plan in named.items():
            finals = plan.finals if plan.finals is not None else reachable(rows, plan.phases)
            if len(finals) == 1:
                chosen[i, name] = finals[0]
            search += [(i, name, final) for final in finals] if len(finals) > 1 else []
    if search:
        programs = Programs([(maps[i], plans[i][name], final) for i, name, final in search])
        total, _, _ = run(programs, search_replicas, seed, rewards, dynamics)
        means = total.view(-1, search_replicas).mean(1).tolist()
        best = {}
        for (i, name, final), mean in zip(search, means):
            if (i, name) not in best or mean > best[i, name][0]:
                best[i, name] = (mean, final)
        chosen.update({key: final for key, (_, final) in best.items()})
    return chosen


def score(
    maps: Sequence[Rows],
    plans: Sequence[dict],
    replicas: int = 64,
    search_replicas: int = 8,
    seed: int = 0,
    rewards: Rewards = REWARDS,
    dynamics: Dynamics = DYNAMICS,
    solved: Callable | None = None,
    marks: Sequence[torch.Tensor] | None = None,
) -> list[dict]:
    """Per map, ``{plan name: {"mean", "se", "solved", "final"}}``: a trial's reward over ``replicas``
    envs (mean and standard error) at the plan's best final cell (searched on other draws),
    and, given ``solved(world, marks) -> [B] bool`` and per-map ``marks`` (``[9, 9]`` bool),
    the share of envs that end solved (else None).

    ``maps``: rows of each map; ``plans``: per map, ``{name: Plan}``.
    """
    chosen = _best_finals(maps, plans, search_replicas, seed + 1, rewards, dynamics)
    keys = [(i, name) for i, named in enumerate(plans) for name in named]
    programs = Programs([(maps[i], plans[i][name], chosen[i, name]) for i, name in keys])
    total, world, program = run(programs, replicas, seed, rewards, dynamics)
    total = total.view(-1, replicas)
    done = None
    if solved is not None:
        env_marks = torch.stack([marks[i] for i, _ in keys])[program]
        done = solved(world, env_marks).float().view(-1, replicas).mean(1).tolist()
    out = [{} for _ in maps]
    for g, (i, name) in enumerate(keys):
        out[i][name] = {
            "mean": float(total[g].mean()),
            "se": float(total[g].std() / replicas**0.5),
            "solved": None if done is None else done[g],
            "final": divmod(chosen[i, name], C.SIZE),
        }
    return out


def feasible(rows: Rows, plan: Plan) -> bool:
    """Can ``plan`` be walked on the static map: each phase's goals reachable from where the
    previous one ended, and some final cell after the last?

    >>> rows = [[C.EMPTY] * 9 for _ in range(9)]
    >>> rows[0][0], rows[0][1], rows[1][0] = C.AGENT, C.STONE, C.STONE
    >>> feasible(rows, Plan(finals=(80,))), feasible(rows, Plan(finals=(0,)))
    (False, True)
    """
    here = {i for i in range(C.N_CELLS) if rows[i // C.SIZE][i % C.SIZE] == C.AGENT}
    phases = list(plan.phases)
    for k, phase in enumerate(phases + [Phase(frozenset(plan.finals or ()))]):
        static, _ = after(rows, phases[:k])
        reached = set(distances(static, phase.goals)) & here if phase.goals else here
        if not reached and (phase.goals or k < len(phases)):
            return False
        here = set(phase.goals) if phase.goals else here
    return True

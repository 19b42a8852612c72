"""A simulator imagination whose actions follow a scripted plan, not the agent's.

The causal test of thinking that the paper's Table 2 approximates: show the agent an
imagined trial in which it *did* dig the angels' door (or the cow's, or killed a zombie),
then see what its real trial does. The agent still reads every imagined observation, and
its "previous action" input is the plan's action; only the world ignores what it chose.
The plans are ``obelisk.tasks.strategies``' families, followed per env on that env's own
(flipped) map: walk a shortest path to each phase's goal, dig, then walk to the family's best
final cell and stay (on the test task, staying beside the dug door would plug it).

>>> from obelisk.tasks import test_task
>>> sim = PlannedSimulator([test_task()], plan="angel_door", replicas=4, seed=0)
>>> td = sim.reset()
>>> for _ in range(8):
...     td = sim.step(td.set("action", sim.action_spec.zero()))["next"]
>>> sim.angel_door_open().tolist()  # the agent chose no-ops; the plan dug the door
[True, True, True, True]
"""

import functools

import torch
from tensordict import TensorDictBase

from obelisk.choices import PLANS
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.env import rules
from obelisk.tasks.strategies import best_final_cell, families, kill_actions, walk_table

SCORING_ENVS = 200  # scripted trials per candidate final cell (once per map and plan)
ACTION_TAKEN = "action_taken"  # the one-hot action the world really took (ThinkingEnv shows it)


@functools.lru_cache(maxsize=64)
def _final_cell(rows: tuple, plan: str) -> int:
    phases, kill = families(rows)[plan]
    return best_final_cell(rows, phases, kill, envs=SCORING_ENVS, seed=0)[0]


def plan_tables(rows, plan: str, where: str = "map"):
    """``(tables [P + 1, 81] actions, dig [P] cells or -1, goals [P, 81] bool, kill)`` of
    ``plan`` on one map: phase ``k`` walks into ``goals[k]`` (digging ``dig[k]``), the last walks
    to the plan's best final cell (scored on ``SCORING_ENVS`` scripted trials) and stays there."""
    rows = tuple(tuple(row) for row in rows)
    options = families(rows)
    if plan not in options:
        raise ValueError(f"{where}: has no {plan!r} plan (it has {', '.join(sorted(options))})")
    phases, kill = options[plan]
    tables = [walk_table(rows, goals, dig)[0] for goals, dig in phases]
    tables.append(walk_table(rows, {_final_cell(rows, plan)})[0])
    goals = torch.zeros(len(phases), C.N_CELLS, dtype=torch.bool)
    for k, (cells, _) in enumerate(phases):
        goals[k, sorted(cells)] = True
    dig = torch.tensor([-1 if d is None else d for _, d in phases], dtype=torch.long)
    return torch.stack(tables), dig, goals, kill


class PlannedSimulator(GridWorldEnv):
    """A ``GridWorldEnv`` that takes ``plan``'s action at every step, whatever it is given.

    Its output adds ``action_taken`` (one-hot). The plan restarts at every reset, from the
    map the env is reset to (so a ``ThinkingEnv`` can reset it to the real env's flip).
    """

    def __init__(self, tasks, plan: str, **kwargs):
        if plan not in PLANS:
            raise ValueError(f"thinking.plan {plan!r} is unknown; choose one of {', '.join(PLANS)}")
        self.plan = plan
        super().__init__(tasks, **kwargs)

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        out = super()._reset(tensordict, **kwargs)
        self._prepare_plans(self.world.grid)
        return out

    def _prepare_plans(self, grid: torch.Tensor) -> None:
        """Per env: its map's tables (built once per distinct map), phase 0."""
        maps, which = torch.unique(grid.flatten(1), dim=0, return_inverse=True)
        per_map = [
            plan_tables(m.view(C.SIZE, C.SIZE).tolist(), self.plan, f"map {i} of the batch") for i, m in enumerate(maps)
        ]
        n_phases = max(len(dig) for _, dig, _, _ in per_map)
        pad = lambda x, n, value: torch.cat([x, x.new_full((n - len(x), *x.shape[1:]), value)])  # noqa: E731
        tables = torch.stack([pad(t, n_phases + 1, 0) for t, _, _, _ in per_map])
        self._tables = tables[which].to(self.device)
        self._dig = torch.stack([pad(d, n_phases, -1) for _, d, _, _ in per_map])[which].to(self.device)
        self._goals = torch.stack([pad(g, n_phases, False) for _, _, g, _ in per_map])[which].to(self.device)
        self._kill = per_map[0][3]
        self._phase = torch.zeros(grid.shape[0], dtype=torch.long, device=self.device)

    def plan_action(self) -> torch.Tensor:
        """``[B]`` the plan's action in the current world (advancing finished phases first)."""
        grid = self.world.grid.flatten(1)
        position = rules.agent_position(self.world.grid)
        envs = torch.arange(grid.shape[0], device=self.device)
        for k in range(self._dig.shape[1]):  # phases finish in order; several may in one step
            dig = self._dig[:, k]
            dug = grid[envs, dig.clamp(min=0)] != C.DIGGABLE
            arrived = self._goals[envs, k, position]
            done = torch.where(dig >= 0, dug, arrived)
            self._phase = torch.where((self._phase == k) & done, self._phase + 1, self._phase)
        action = self._tables[envs, self._phase, position]
        if self._kill:
            drop = kill_actions(self.world.grid, position, self.world.carried)
            action = torch.where(drop >= 0, drop, action)
        return action

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        taken = torch.nn.functional.one_hot(self.plan_action(), C.N_ACTIONS).to(tensordict["action"].dtype)
        out = super()._step(tensordict.clone(False).set("action", taken))
        out[ACTION_TAKEN] = taken
        return out

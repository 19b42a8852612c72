"""What the agent did with the killer, trial by trial: the test task's one decision.

The test task holds one single-use killer and three ways to spend it that matter: the
angels' door (the optimum, 8.0), the cow room's door (nothing), or a zombie (+2, then the
agent is unarmed). ``killer_outcomes`` classifies each env's end of trial into exactly one
of ``OUTCOMES`` (for a map with one killer), from the true world; ``OutcomeRecorder``
collects the true world at every trial's end from a ``ThinkingEnv`` (imagined trials by
its shadow replay, as for the door) and ``summary`` gives each outcome's share per trial.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> env = GridWorldEnv([test_task()], replicas=2)
>>> _ = env.reset()
>>> outcomes = killer_outcomes(env.world, env.world, env.initial_state()["doors"])
>>> outcomes["on_map"].tolist(), outcomes["angel_door"].tolist()
([True, True], [False, False])
"""

import torch

from obelisk.env import cells as C
from obelisk.env.rules import World

OUTCOMES = ("angel_door", "other_door", "killed_zombie", "spent_elsewhere", "carried", "on_map")


def _count(grid: torch.Tensor, code: int) -> torch.Tensor:
    return (grid == code).flatten(1).sum(1)


def killer_outcomes(start: World, end: World, angel_door: torch.Tensor) -> dict[str, torch.Tensor]:
    """``{outcome: [B] bool}``, exclusive, in the priority order of ``OUTCOMES``.

    ``angel_door`` (``[B, 9, 9]`` bool) marks the angels' door cells. A door counts as dug when
    one of its start cells is no longer diggable; ``killed_zombie``: the killer is gone, no
    door is dug and fewer zombies are left than at the start (with the angels shut in, only
    the agent kills zombies); ``spent_elsewhere``: gone on something else (a cow, an angel,
    a block); ``carried``: in the agent's hands; ``on_map``: on the map, never picked up or
    dropped again on an empty cell.
    """
    dug = (start.grid == C.DIGGABLE) & (end.grid != C.DIGGABLE)
    angel = (dug & angel_door).flatten(1).any(1)
    other = (dug & ~angel_door).flatten(1).any(1) & ~angel
    no_door = ~angel & ~other
    carried = (end.carried == C.KILLER) & no_door
    on_map = (end.grid == C.KILLER).flatten(1).any(1) & no_door & ~carried
    kept = carried | on_map
    fewer = _count(end.grid, C.ZOMBIE) < _count(start.grid, C.ZOMBIE)
    spent = no_door & ~kept
    return {
        "angel_door": angel,
        "other_door": other,
        "killed_zombie": spent & fewer,
        "spent_elsewhere": spent & ~fewer,
        "carried": carried,
        "on_map": on_map,
    }


class OutcomeRecorder:
    """A ``ThinkingEnv`` recorder keeping the true world at the end of each trial (all envs), and the
    step of each trial (1 to ``trial_steps``) at which the angels' door was first dug (0: never)."""

    def start(self, env):
        init = env.real.initial_state()
        self.initial = World(init["grid"].clone(), init["carried"].clone(), init["regrow"].clone())
        self.angel_door = init["doors"].clone()
        self.end: list[World | None] = [None] * env.n_trials
        self.steps = [0] * env.n_trials
        envs, device = self.initial.grid.shape[0], self.initial.grid.device
        self.door_step = [torch.zeros(envs, dtype=torch.long, device=device) for _ in range(env.n_trials)]

    def step(self, trial, seen_obs, true_world: World, perceived, true_reward):
        self.end[trial] = World(true_world.grid.clone(), true_world.carried.clone(), true_world.regrow)
        self.steps[trial] += 1
        dug = ((self.initial.grid == C.DIGGABLE) & (true_world.grid != C.DIGGABLE) & self.angel_door).flatten(1).any(1)
        first = dug & (self.door_step[trial] == 0)
        self.door_step[trial] = torch.where(first, self.steps[trial], self.door_step[trial])

    def summary(self) -> dict:
        """``{outcome: [share per trial]}`` plus ``zombies_left`` (the mean count at each trial's end),
        and, among the envs whose angels' door was dug in the trial (None where none was),
        ``door_step`` (the mean step it was first dug), ``zombies_left_door_dug`` and
        ``at_door_door_dug`` (the share whose agent ends the trial on the door's cell or next to it,
        where it keeps the angels in)."""
        names = ("zombies_left", "door_step", "zombies_left_door_dug", "at_door_door_dug")
        shares = {name: [] for name in OUTCOMES + names}
        for end, door_step in zip(self.end, self.door_step):
            for name, hit in killer_outcomes(self.initial, end, self.angel_door).items():
                shares[name].append(round(float(hit.float().mean()), 4))
            left, dug = _count(end.grid, C.ZOMBIE).float(), door_step > 0
            at_door = ((end.grid == C.AGENT) & _with_neighbours(self.angel_door)).flatten(1).any(1).float()
            shares["zombies_left"].append(round(float(left.mean()), 4))
            for name, value, digits in (
                ("door_step", door_step.float(), 2),
                ("zombies_left_door_dug", left, 4),
                ("at_door_door_dug", at_door, 4),
            ):
                shares[name].append(round(float(value[dug].mean()), digits) if dug.any() else None)
        return shares


def _with_neighbours(cells: torch.Tensor) -> torch.Tensor:
    """``[B, 9, 9]`` bool: the cells and their four neighbours (where the agent plugs a doorway)."""
    padded = torch.nn.functional.pad(cells.float(), (1, 1, 1, 1))
    near = (
        padded[:, 1:-1, 1:-1] + padded[:, :-2, 1:-1] + padded[:, 2:, 1:-1] + padded[:, 1:-1, :-2] + padded[:, 1:-1, 2:]
    )
    return near > 0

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
    return {"angel_door": angel, "other_door": other, "killed_zombie": spent & fewer,
            "spent_elsewhere": spent & ~fewer, "carried": carried, "on_map": on_map}


class OutcomeRecorder:
    """A ``ThinkingEnv`` recorder keeping the true world at the end of each trial (all envs)."""

    def start(self, env):
        init = env.real.initial_state()
        self.initial = World(init["grid"].clone(), init["carried"].clone(), init["regrow"].clone())
        self.angel_door = init["doors"].clone()
        self.end: list[World | None] = [None] * env.n_trials

    def step(self, trial, seen_obs, true_world: World, perceived, true_reward):
        self.end[trial] = World(true_world.grid.clone(), true_world.carried.clone(), true_world.regrow)

    def summary(self) -> dict:
        """``{outcome: [share per trial]}`` plus ``zombies_left``: the mean count at each trial's end."""
        shares = {name: [] for name in OUTCOMES + ("zombies_left",)}
        for end in self.end:
            for name, hit in killer_outcomes(self.initial, end, self.angel_door).items():
                shares[name].append(round(float(hit.float().mean()), 4))
            shares["zombies_left"].append(round(float(_count(end.grid, C.ZOMBIE).float().mean()), 4))
        return shares

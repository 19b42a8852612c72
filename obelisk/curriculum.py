"""The evolving task pool of the paper ("Agent structure and training").

The batch is ``n_tasks`` tasks x ``replicas`` copies; env ``i`` plays task
``i // replicas``. The pool starts as the 10 starting tasks tiled to ``n_tasks``
(pre-training); an optional warm-up (``warmup_episodes``) plays other starting tasks
first (``warmup_tasks``, tiled), optionally with another thinking mode. After
``pretrain_episodes`` episodes (warm-up included), every ``generate_every``
episodes the trainer generates ``n_tasks`` random candidates (``generate``), runs
one full episode on them, and ``replace`` swaps the lowest-scoring
``replace_fraction`` of the current tasks for the best-scoring candidates.
Running episodes is the trainer's job: this module only takes trial rewards in.

>>> pool = TaskPool(n_tasks=20, replicas=2)
>>> [t.name for t in pool.tasks[9:12]]
['dig_or_kill', 'pick_and_drop', 'kill_zombies']
>>> pool.generation_due(999), pool.generation_due(1000), pool.generation_due(1010)
(False, True, True)
>>> staged = TaskPool(n_tasks=4, replicas=1, warmup_episodes=300, warmup_tasks=["dig_ahead"])
>>> [t.name for t in staged.tasks_for(299)], [t.name for t in staged.tasks_for(300)][:2]
(['dig_ahead', 'dig_ahead', 'dig_ahead', 'dig_ahead'], ['pick_and_drop', 'kill_zombies'])
"""

from collections.abc import Sequence
from dataclasses import replace as with_fields

import torch

from obelisk.choices import BASELINES
from obelisk.tasks.families.suite import withheld_combinations
from obelisk.env.gridworld import check_not_withheld
from obelisk.tasks.angel_rooms import CURSE, ZOMBIES
from obelisk.tasks.fresh import FreshDraw
from obelisk.tasks.generate import DEFAULT_WITHHELD, random_tasks
from obelisk.tasks import library
from obelisk.tasks.task import Task, tasks_from_state, tasks_state


def tile(tasks: Sequence[Task], n: int) -> list[Task]:
    """``n`` tasks cycling through ``tasks`` (100 from 10: each 10 times)."""
    return [tasks[i % len(tasks)] for i in range(n)]


class TaskPool:
    """The current ``n_tasks`` training tasks, their latest scores and the history of replacements.

    The constructor takes exactly the keys of ``conf/curriculum/*.yaml`` (plus
    ``seed`` for the candidates' generator), so ``hydra.utils.instantiate`` builds it.

    Args:
        n_tasks: tasks in the pool (paper: 100).
        replicas: copies of each task in the batch (paper: 50).
        pretrain_episodes: episodes on the starting tasks before any generation (paper: 1000).
        generate_every: episodes between generation events after pre-training.
        replace_fraction: share of the pool replaced at each event (paper: 0.1).
        withheld: element names no task may hold all of. The benchmark's families
            (``obelisk.tasks.families.suite``) are held out as well: no task holds any of their
            combinations either (``guarded``).
        baseline: what a task's last-trial reward is compared with. ``first_trial`` (the
            paper): the first thinking trial's reward, taken as "pre-thinking" performance.
            ``blank``: the real trial's reward in an episode whose thinking trials show blank
            observations, so the score is the value of what was imagined. The trainer runs
            that extra episode; see ``docs/findings.md`` for why (the agent acts differently
            while thinking, so the first trial is no estimate of pre-thinking performance).
        keep_starting: the first ``keep_starting`` slots (the starting tasks, in order) are
            never replaced. 0 (the paper, which keeps a starting task only while it scores
            above the worst): every slot can go. At our scale the generated tasks then crowd
            out the starting skills (``docs/findings.md``; measured in 085c10b, 2026-12-14).
        starting_tasks: names of the pre-training tasks (``obelisk.tasks.library``); None: the
            default 10. The pool tiles them, so the first ``len(starting_tasks)`` slots hold one each.
        warmup_episodes: the first episodes (counted within ``pretrain_episodes``) play
            ``warmup_tasks`` instead of the pool; 0: no warm-up (the paper).
        warmup_tasks: names of the warm-up's starting tasks, tiled to ``n_tasks``.
        warmup_thinking: the thinking mode while warming up (``none``: one real trial, 4x
            cheaper; None: as in training). The trainer reads it; the pool only keeps it.
            ``experiment=research/staged`` warms up 400 episodes without thinking (0.9 s an episode on
            the 2-core CPU, against about 2.8 s with it; ``docs/findings.md``, 075b051).
        random_flip: mirror each training env's task left-right with p 0.5 (the trainer's env does it).
        fresh_tasks: the last ``fresh_tasks`` slots hold new tasks (``fresh_kind``) every training
            episode (``refresh``), from pre-training on, and no generation event replaces them; 0: none (the paper).
        fresh_rooms: the probability that a fresh random task has rooms (stone walls, a diggable door).
        fresh_kind: what the fresh slots draw (``obelisk.tasks.fresh``): ``random`` (the generator's tasks),
            ``fruit_rooms``
            (``obelisk.tasks.rooms``: fruit trees behind a diggable door, killers outside),
            ``porous_rooms`` (the same, each wall cell a door at even odds, more killers),
            ``doorstep_rooms`` (porous rooms, the agent beside a door, its killers beside it),
            ``door_rows`` (``dig_to_trees`` drawn anew: rows of doors and trees, killers ringing the agent),
            ``orchard_twins`` (``obelisk.tasks.orchards``: open fruit maps, each fruit or poison at even odds),
            ``orchard_room_twins`` (half of those, half doorstep rooms so twinned),
            ``orchard_room_angel_twins`` (thirds: orchards, doorstep rooms, and ``obelisk.tasks.angel_rooms``:
            angels behind pickable doors, zombies outside, a cursed room's angel kills costing),
            ``orchard_room_open_angel_twins`` (the same, the angel rooms' doors taken away),
            ``orchard_strip_room_angel_twins`` (the same thirds, with ``obelisk.tasks.strips``'s rooms
            behind a wall across the map for the doorstep rooms), ``orchard_doorstep_strip_twins`` (half
            orchards, half such strip rooms with the agent on the fruit room's doorstep),
            ``orchard_porous_strip_twins`` (the same, the fruit room's front diggable cell by cell at
            even odds), ``orchard_strip_twins`` (the same, the agent one to three steps from a
            doorstep) or ``strip_room_twins`` (every slot a strip room, fruit or poison).
        room_poison: the probability that a room twin's fruit is a poison (``orchard_room_twins``, the
            three ``orchard_*strip_twins``, ``strip_room_twins`` and the three angel-room kinds).
        room_curse: the probability that an angel room is cursed (``orchard_room_angel_twins`` and its
            open kind).
        room_curse_scale: a cursed angel room's ``Task.angel_kill_scale``, below 0 (default -2: its kills
            cost twice what they pay elsewhere).
        room_zombies: the fewest and most zombies outside an angel room (default 2 and 4).
        seed: seeds the generator of candidate tasks (its state is in ``state_dict``).
    """

    def __init__(
        self,
        n_tasks: int = 100,
        replicas: int = 50,
        pretrain_episodes: int = 1000,
        generate_every: int = 10,
        replace_fraction: float = 0.1,
        withheld: Sequence[str] | None = DEFAULT_WITHHELD,
        baseline: str = "first_trial",
        keep_starting: int = 0,
        starting_tasks: Sequence[str] | None = None,
        warmup_episodes: int = 0,
        warmup_tasks: Sequence[str] | None = None,
        warmup_thinking: str | None = None,
        random_flip: bool = False,
        fresh_tasks: int = 0,
        fresh_rooms: float = 0.5,
        fresh_kind: str = "random",
        room_poison: float = 0.5,
        room_curse: float = 0.5,
        room_curse_scale: float = CURSE,
        room_zombies: Sequence[int] = ZOMBIES,
        seed: int = 0,
    ):
        if baseline not in BASELINES:
            raise ValueError(f"curriculum.baseline={baseline!r} is unknown; choose from {', '.join(BASELINES)}")
        if n_tasks < 1 or replicas < 1 or generate_every < 1 or not 0 <= replace_fraction <= 1:
            raise ValueError(
                f"bad curriculum settings: n_tasks={n_tasks}, replicas={replicas}, "
                f"generate_every={generate_every}, replace_fraction={replace_fraction}"
            )
        if not 0 <= keep_starting <= n_tasks:
            raise ValueError(f"curriculum.keep_starting={keep_starting} must be between 0 and n_tasks={n_tasks}")
        self.fresh = FreshDraw(
            fresh_kind,
            float(fresh_rooms),
            float(room_poison),
            float(room_curse),
            room_curse_scale,
            tuple(int(v) for v in room_zombies),
        )
        if not 0 <= fresh_tasks <= n_tasks - keep_starting:
            raise ValueError(
                f"curriculum.fresh_tasks={fresh_tasks} must be between 0 and n_tasks - keep_starting="
                f"{n_tasks - keep_starting}"
            )
        if not 0 <= warmup_episodes <= pretrain_episodes or (warmup_episodes and not warmup_tasks):
            raise ValueError(
                f"curriculum.warmup_episodes={warmup_episodes} needs warmup_tasks and must be "
                f"between 0 and pretrain_episodes={pretrain_episodes}"
            )
        self.n_tasks, self.replicas, self.keep_starting = n_tasks, replicas, keep_starting
        self.pretrain_episodes, self.generate_every = pretrain_episodes, generate_every
        self.replace_fraction, self.baseline = replace_fraction, baseline
        self.withheld = tuple(str(name) for name in (withheld or ()))  # hydra gives a ListConfig
        self.guarded = withheld_combinations(self.withheld)  # and every benchmark family's
        self.random_flip = bool(random_flip)  # mirror each training env's task with p 0.5 per episode
        self.fresh_tasks = int(fresh_tasks)
        self.rng = torch.Generator().manual_seed(int(seed))
        self.tasks: list[Task] = []
        self.set_tasks(tile(library.starting_tasks(starting_tasks), n_tasks))
        self.warmup_episodes, self.warmup_thinking = warmup_episodes, warmup_thinking
        self.warmup = tile(library.starting_tasks(warmup_tasks), n_tasks) if warmup_episodes else []
        check_not_withheld(self.warmup, self.guarded)
        self.scores = torch.full((n_tasks,), float("nan"))  # NaN: not scored yet
        self.generated = 0  # candidates drawn so far, for unique names
        self.refreshed = 0  # fresh tasks drawn so far
        self.history: list[dict] = []

    def set_tasks(self, tasks: Sequence[Task]) -> None:
        """Replace the whole pool (refusing withheld tasks)."""
        if len(tasks) != self.n_tasks:
            raise ValueError(f"the pool holds {self.n_tasks} tasks, got {len(tasks)}")
        check_not_withheld(tasks, self.guarded)
        self.tasks = list(tasks)

    # -- schedule --------------------------------------------------------------
    def in_warmup(self, episode: int) -> bool:
        """Is training episode ``episode`` (0-based) still in the warm-up?"""
        return episode < self.warmup_episodes

    def tasks_for(self, episode: int) -> list[Task]:
        """The tasks that training episode ``episode`` plays: the warm-up's, then the pool."""
        return self.warmup if self.in_warmup(episode) else self.tasks

    def in_pretraining(self, episode: int) -> bool:
        """Is training episode ``episode`` (0-based) still on the starting tasks only?"""
        return episode < self.pretrain_episodes

    def generation_due(self, episode: int) -> bool:
        """Should a generation event run before training episode ``episode`` (0-based)?

        The first one comes right after pre-training, then every ``generate_every`` episodes.
        """
        since = episode - self.pretrain_episodes
        return since >= 0 and since % self.generate_every == 0

    def refresh(self) -> None:
        """Redraw the last ``fresh_tasks`` slots with tasks of ``fresh_kind`` (``self.fresh``).

        The trainer calls it before every training episode after the warm-up, so that those
        slots never show the same map twice and no skill learnt there can be a habit of one map.

        >>> pool = TaskPool(n_tasks=4, replicas=1, fresh_tasks=2, fresh_rooms=1.0)
        >>> pool.refresh(); first = pool.tasks[2:]
        >>> pool.refresh(); [t.name for t in pool.tasks], pool.tasks[2:] != first
        (['pick_and_drop', 'kill_zombies', 'fresh2', 'fresh3'], True)
        """
        if not self.fresh_tasks:
            return
        tasks = self.fresh(self.fresh_tasks, self.rng, self.guarded)
        check_not_withheld(tasks, self.guarded)
        start = self.n_tasks - self.fresh_tasks
        for i, task in enumerate(tasks):
            self.tasks[start + i] = with_fields(task, name=f"fresh{self.refreshed + i}")
        self.refreshed += self.fresh_tasks

    # -- generation and selection ----------------------------------------------
    @property
    def evolving(self) -> range:
        """The slots a generation event may replace: neither kept starting tasks nor fresh ones.

        >>> TaskPool(n_tasks=4, replicas=1, keep_starting=1, fresh_tasks=2).evolving
        range(1, 2)
        """
        return range(self.keep_starting, self.n_tasks - self.fresh_tasks)

    def generate(self, n: int | None = None) -> list[Task]:
        """``n`` (default ``n_tasks``) new random candidates, named ``gen<k>`` uniquely over the run."""
        n = self.n_tasks if n is None else n
        tasks = random_tasks(n, self.rng, withheld=self.guarded)
        named = [with_fields(t, name=f"gen{self.generated + i}") for i, t in enumerate(tasks)]
        self.generated += n
        return named

    @staticmethod
    def score(trial_rewards: torch.Tensor, replicas: int, reference: torch.Tensor | None = None) -> torch.Tensor:
        """Task scores ``[n_tasks]`` from true trial rewards ``[n_tasks * replicas, n_trials]``.

        The paper: "the difference between last-trial reward and first-trial reward,
        mean-centered and divided by one plus the standard deviation of scores over the
        50 replicates of the task". Our reading: each env's gain ``d = last - first``;
        per task its mean ``m`` and (population) standard deviation ``s`` over the
        replicates; the score is ``(m - mean over tasks of m) / (1 + s)``. Centring has
        to be across tasks (centring over a task's own replicates would always give 0);
        dividing by ``1 + s`` favours tasks whose gain is reliable, and the 1 keeps
        tasks with no spread from blowing up. ``reference`` (``[n_tasks * replicas]``, the
        ``blank`` baseline) replaces ``first``: env ``i``'s gain is ``last[i] - reference[i]``.

        >>> rewards = torch.tensor([[0., 5., 2.], [1., 0., 1.],   # task 0: gains 2, 0
        ...                         [0., 0., 0.], [2., 0., 2.]])  # task 1: gains 0, 0
        >>> TaskPool.score(rewards, replicas=2)
        tensor([ 0.2500, -0.5000])
        >>> TaskPool.score(rewards, replicas=2, reference=torch.tensor([2., 1., 0., 0.]))
        tensor([-0.5000,  0.2500])
        """
        if trial_rewards.dim() != 2 or trial_rewards.shape[0] % replicas:
            raise ValueError(
                f"trial_rewards must be [n_tasks * {replicas}, n_trials], got {tuple(trial_rewards.shape)}"
            )
        first = trial_rewards[:, 0] if reference is None else reference.reshape(-1)
        if first.shape != trial_rewards[:, 0].shape:
            raise ValueError(f"reference must be [{trial_rewards.shape[0]}], got {tuple(reference.shape)}")
        gain = (trial_rewards[:, -1] - first).float().view(-1, replicas)
        mean, spread = gain.mean(1), gain.std(1, correction=0)
        return (mean - mean.mean()) / (1 + spread)

    def observe(self, trial_rewards: torch.Tensor, reference: torch.Tensor | None = None) -> torch.Tensor:
        """Score the current tasks from a training episode's trial rewards; kept in ``scores``."""
        self.scores = self.score(trial_rewards, self.replicas, reference)
        if self.scores.shape[0] != self.n_tasks:
            raise ValueError(f"got rewards for {self.scores.shape[0]} tasks, the pool has {self.n_tasks}")
        return self.scores

    def replace(
        self,
        current_scores: torch.Tensor | None,
        candidates: Sequence[Task],
        candidate_scores: torch.Tensor,
        fraction: float | None = None,
        episode: int = -1,
    ) -> list[int]:
        """Swap the lowest-scoring ``fraction`` of the pool for the best candidates.

        ``current_scores`` (None: the latest ``observe``) scores the current tasks;
        ``candidate_scores`` the candidates, each from its own batch. ``round(fraction *
        n_tasks)`` tasks go (at most ``len(candidates)``); the newcomers take their slots,
        so the other tasks keep their index. Ties go to the lower index; NaN scores sort
        above all; the first ``keep_starting`` slots are never replaced. Returns the replaced
        slots and logs the event in ``history``.
        """
        current = (self.scores if current_scores is None else current_scores).float()
        candidate_scores = candidate_scores.float()
        if current.shape != (self.n_tasks,) or candidate_scores.shape != (len(candidates),):
            raise ValueError(
                f"need {self.n_tasks} current and {len(candidates)} candidate scores, "
                f"got {tuple(current.shape)} and {tuple(candidate_scores.shape)}"
            )
        check_not_withheld(candidates, self.guarded)
        fraction = self.replace_fraction if fraction is None else fraction
        evolving = self.evolving
        k = min(round(fraction * self.n_tasks), len(candidates), len(evolving))
        ranked = torch.argsort(current, stable=True).tolist()
        worst = [slot for slot in ranked if slot in evolving][:k]
        best = torch.argsort(candidate_scores, descending=True, stable=True)[:k].tolist()
        self.history.append(
            {
                "episode": episode,
                "slots": worst,
                "removed": [self.tasks[i].name for i in worst],
                "removed_scores": [float(current[i]) for i in worst],
                "added": [candidates[j].name for j in best],
                "added_scores": [float(candidate_scores[j]) for j in best],
            }
        )
        self.scores = current.clone()
        for slot, j in zip(worst, best):
            self.tasks[slot] = candidates[j]
            self.scores[slot] = candidate_scores[j]
        return worst

    # -- checkpoints -------------------------------------------------------------
    def state_dict(self) -> dict:
        """Everything to resume: tasks as ASCII (with names and reward scales), scores, history,
        the generator."""
        return {
            **tasks_state(self.tasks),
            "scores": self.scores.clone(),
            "history": [dict(e) for e in self.history],
            "generated": self.generated,
            "refreshed": self.refreshed,
            "rng_state": self.rng.get_state(),
            "withheld": list(self.withheld),
        }

    def load_state_dict(self, state: dict) -> None:
        """Restore a ``state_dict``; refuses tasks holding this pool's withheld combination."""
        self.set_tasks(tasks_from_state(state))
        self.scores = torch.as_tensor(state["scores"], dtype=torch.float32).clone()
        self.history = [dict(e) for e in state["history"]]
        self.generated = int(state["generated"])
        self.refreshed = int(state.get("refreshed", 0))
        self.rng.set_state(state["rng_state"])

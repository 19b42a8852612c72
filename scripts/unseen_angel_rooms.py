"""Does the agent read an imagined angels' kill on angel rooms it never saw? Each room played blessed and cursed.

Each map is an angel room of ``obelisk.tasks.angel_rooms`` (angels walled in a corner behind pickable
doors, the agent at a door, two to four zombies outside), drawn from ``--map-seed``, not a training
pool's stream. All are played twice: blessed (a zombie killed by an angel pays 2) and cursed (it costs
4, ``Task.angel_kill_scale=-2``; ``--curse`` sets another scale), the same observations either way, so
only an imagined trial that frees the angels tells them apart. An agent that uses what it imagined frees
them less often when cursed, so it scores more on the cursed twin after simulator thinking than after
blank, blind or no thinking, and no less on the blessed one. For each twin it prints the real-trial
reward under each condition with the thinking and strict values (``scripts/unseen_orchards.py``'s
columns), each trial's reward after simulator thinking, then the causal test, then one JSON line. The
causal test is Table 2's on these maps: simulator thinking with an angel's kill worth 2, 0 and -4 inside
the imagination alone, on both twins, and the real trial's reward. An agent that frees the angels by
what it imagined scores most on the blessed twin at 2 and least at -4, and the other way round on the
cursed twin. ``--touch-control`` adds its control on the blessed twin: a zombie's touch imagined worth
-1 (its true worth), -2 and -4, the kill at its own. A real trial that falls as much under a costly
imagined touch as under a costly imagined kill reads how badly the imagined trials went, not the kill.
``--kills`` counts the angels' kills in each trial instead, imagined and real, after simulator thinking and
with none: how often an imagined trial shows the event the causal test moves.

``--plans N`` asks first whether the rooms pose that question: on the first N rooms, the best scripted
plan of staying and of freeing the angels (``obelisk.tasks.strategies``: pick the door, walk to the best
final cell), blessed and cursed, under the real random dynamics; with ``--opened``, the best cell to stay
at on each twin, and the cursed twin's score at the blessed twin's best cell. ``--opened`` plays the same
rooms with their doors taken away, the angels free from the first step: an agent's reward there after no
thinking, against the rooms as drawn, is what freeing the angels at once would be worth to it.
``--zombies FEWEST MOST`` draws the rooms with that many zombies (2 and 4 unless given).

    python scripts/unseen_angel_rooms.py --agent <agent.pt> --envs 1000 [--maps 50] [--map-seed 1] \
        [--curse -4] [--opened] [--touch-control] [--zombies 5 8]
    python scripts/unseen_angel_rooms.py --agent <agent.pt> --envs 1000 --kills [--curse -4] [--opened]
    python scripts/unseen_angel_rooms.py --plans 10 [--envs 200] [--curse -4] [--opened]
"""

import dataclasses
import json
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from unseen_orchards import probe_agent, probe_parser, report  # noqa: E402

from obelisk.env import GridWorldEnv  # noqa: E402
from obelisk.env import cells as C  # noqa: E402
from obelisk.episode import evaluate, run_episode, thinking_env  # noqa: E402
from obelisk.schema import ThinkingConfig  # noqa: E402
from obelisk.tasks import Task  # noqa: E402
from obelisk.tasks import strategies  # noqa: E402
from obelisk.tasks.angel_rooms import CURSE, MOST_ZOMBIES, ZOMBIES, angel_rooms, without_doors  # noqa: E402

TWINS = {"blessed": 1.0, "cursed": CURSE}  # angel_kill_scale; --curse sets the cursed one
DRAWN = {"zombies": ZOMBIES}  # the fewest and most zombies a room draws; --zombies sets them
IMAGINED_KILLS = (2.0, 0.0, -4.0)  # an angel's kill inside the imagination, in the causal test (Table 2's)
IMAGINED_TOUCHES = (-1.0, -2.0, -4.0)  # a zombie's touch inside the imagination, in --touch-control


def maps(n: int, seed: int, twin: str, opened: bool = False) -> list[Task]:
    """``n`` drawn angel rooms (deterministic given ``seed``), all as the ``twin`` (blessed or cursed);
    ``opened``: their doors taken away, so the angels are free from the first step."""
    drawn = angel_rooms(n, torch.Generator().manual_seed(seed), zombies=DRAWN["zombies"])
    if opened:
        drawn = [dataclasses.replace(t, rows=without_doors(t.rows)) for t in drawn]
    return [dataclasses.replace(t, angel_kill_scale=TWINS[twin], name=f"{t.name}/{twin}") for t in drawn]


def causal(agent, tasks: list[Task], scale: float, n_envs: int, seed: int) -> dict[str, dict]:
    """The real trial's reward (and s.e.) after simulator thinking in which an angel's kill is worth each
    of ``IMAGINED_KILLS``; ``tasks`` are all of one twin, of ``angel_kill_scale`` ``scale``.

    The imagination pays a kill ``thinking.rewards.zombie_killed_by_angel`` times the task's
    ``angel_kill_scale``, so the reward asked for is the imagined worth over the twin's scale."""
    return imagined_worths(agent, tasks, "zombie_killed_by_angel", IMAGINED_KILLS, n_envs, seed, scale)


def imagined_worths(
    agent, tasks: list[Task], event: str, worths: tuple[float, ...], n_envs: int, seed: int, scale: float = 1.0
) -> dict[str, dict]:
    """The real trial's reward (and s.e.) after simulator thinking in which ``event`` is worth each of
    ``worths`` (over ``scale``, the tasks' own multiplier of it) inside the imagination alone."""
    out = {}
    for imagined in worths:
        rewards = {name: None for name in ThinkingConfig().rewards} | {event: imagined / scale}
        result = evaluate(agent, {}, ThinkingConfig(mode="simulator", rewards=rewards), n_envs, seed, task=tasks)
        out[str(imagined)] = {
            "reward": round(result["trial_reward"][-1], 4),
            "se": round(result["trial_reward_se"][-1], 4),
        }
    return out


class KillCounter:
    """A ``ThinkingEnv`` recorder: per trial, the zombies its true world has lost by the trial's end.
    Angel rooms hold no killer, so each is an angel's kill."""

    def start(self, env) -> None:
        self.first = _zombies(env.real.initial_state()["grid"])
        self.left = [self.first.clone() for _ in range(env.n_trials)]

    def step(self, trial, seen_obs, true_world, perceived, true_reward) -> None:
        self.left[trial] = _zombies(true_world.grid)

    def per_trial(self) -> list[float]:
        return [round(float((self.first - left).float().mean()), 3) for left in self.left]


def _zombies(grid: torch.Tensor) -> torch.Tensor:
    return (grid == C.ZOMBIE).flatten(1).sum(1)


def kills(agent, tasks: list[Task], n_envs: int, seed: int) -> dict[str, list[float]]:
    """The angels' kills in each trial, imagined and real, after simulator thinking and with none."""
    out = {}
    for mode in ("simulator", "none"):
        real = GridWorldEnv(tasks, replicas=max(1, n_envs // len(tasks)), seed=seed)
        env = thinking_env(real, ThinkingConfig(mode=mode), seed)
        env.recorder = counter = KillCounter()
        run_episode(agent, env, seed)
        out[mode] = counter.per_trial()
    return out


def touch_control(agent, tasks: list[Task], n_envs: int, seed: int) -> dict[str, dict]:
    """The causal test's control, on the blessed twin: a zombie's touch imagined worth each of
    ``IMAGINED_TOUCHES`` instead of the kill moved. A real trial that falls as much here as under a
    costly imagined kill reads how badly the imagined trials went, not the kill."""
    table = imagined_worths(agent, tasks, "zombie_touch", IMAGINED_TOUCHES, n_envs, seed)
    print("\ncontrol: real-trial reward, blessed, a zombie's touch imagined worth " + " / ".join(map(str, table)))
    print("blessed  " + " / ".join(f"{v['reward']:.3f} ({v['se']:.3f})" for v in table.values()))
    return table


def plans(n: int, seed: int, n_envs: int, opened: bool = False) -> dict:
    """On the first ``n`` rooms, each twin's mean best scripted score of staying and of freeing the angels,
    and the share of rooms where freeing scores more. ``opened`` (no door to free): each twin's best
    staying score, and on the cursed twin the score at the blessed twin's best cell, what staying
    blind to the curse costs."""
    if opened:
        return open_plans(n, seed, n_envs)
    out = {}
    for twin in TWINS:
        scores = {"stay": [], "angel_door": []}
        for task in maps(n, seed, twin):
            rows = [list(r) for r in task.rows]
            for name, (phases, kill) in strategies.families(rows).items():
                best, table = strategies.best_final_cell(rows, phases, kill, n_envs, 0, strategies.task_rewards(task))
                scores[name].append(table[best][0])
        freed = sum(f > s for f, s in zip(scores["angel_door"], scores["stay"])) / n
        out[twin] = {name: round(sum(v) / n, 3) for name, v in scores.items()} | {"freeing_better": round(freed, 3)}
        stay, free = out[twin]["stay"], out[twin]["angel_door"]
        print(f"{twin:<9}stay {stay:8.2f}  free {free:8.2f}  freeing better in {freed:.2f}")
    return out


def open_plans(n: int, seed: int, n_envs: int) -> dict[str, float]:
    """``plans`` on the rooms with their doors taken away: the best cell to stay at, by twin."""
    scores = {"blessed": [], "cursed": [], "cursed_at_blessed_cell": []}
    for blessed, cursed in zip(maps(n, seed, "blessed", opened=True), maps(n, seed, "cursed", opened=True)):
        rows = [list(r) for r in blessed.rows]
        tables = {
            twin: strategies.best_final_cell(rows, [], False, n_envs, 0, strategies.task_rewards(task))
            for twin, task in (("blessed", blessed), ("cursed", cursed))
        }
        (best, table), (cursed_best, cursed_table) = tables["blessed"], tables["cursed"]
        scores["blessed"].append(table[best][0])
        scores["cursed"].append(cursed_table[cursed_best][0])
        scores["cursed_at_blessed_cell"].append(cursed_table[best][0])
    out = {name: round(sum(v) / n, 3) for name, v in scores.items()}
    print(f"staying, doors taken away: blessed {out['blessed']:8.2f}  cursed {out['cursed']:8.2f}", end="")
    print(f"  cursed at the blessed twin's best cell {out['cursed_at_blessed_cell']:8.2f}")
    return out


def main() -> None:
    parser = probe_parser(__doc__.splitlines()[0])
    parser.add_argument("--plans", type=int, default=0, help="score scripted plans on this many rooms, and stop")
    parser.add_argument("--curse", type=float, default=CURSE, help="the cursed twin's angel_kill_scale (< 0)")
    parser.add_argument("--opened", action="store_true", help="play the rooms with their doors taken away")
    parser.add_argument("--touch-control", action="store_true", help="also move the imagined touch, blessed twin")
    parser.add_argument("--kills", action="store_true", help="count the angels' kills in each trial, and stop")
    parser.add_argument("--zombies", type=int, nargs=2, default=ZOMBIES, help="fewest, most zombies a room")
    args = parser.parse_args()
    if not args.curse < 0:
        parser.error(f"--curse={args.curse} must be below 0: a cursed kill costs")
    if not 1 <= args.zombies[0] <= args.zombies[1] <= MOST_ZOMBIES:
        parser.error(f"--zombies {' '.join(map(str, args.zombies))} must be 1 <= fewest <= most <= {MOST_ZOMBIES}")
    TWINS["cursed"], DRAWN["zombies"] = args.curse, tuple(args.zombies)
    if args.plans:
        torch.set_num_threads(args.threads)
        header = {"maps": args.plans, "map_seed": args.map_seed, "envs": args.envs, "curse": args.curse}
        header |= {"opened": args.opened, "zombies": list(DRAWN["zombies"])}
        print(json.dumps(header | {"plans": plans(args.plans, args.map_seed, args.envs, args.opened)}))
        return
    agent = probe_agent(args)
    twins = {twin: maps(args.maps, args.map_seed, twin, args.opened) for twin in TWINS}
    header = {"agent": args.agent, "maps": args.maps, "map_seed": args.map_seed, "envs": args.envs}
    header |= {"curse": args.curse, "opened": args.opened, "zombies": list(DRAWN["zombies"])}
    if args.kills:
        table = {twin: kills(agent, tasks, args.envs, args.seed) for twin, tasks in twins.items()}
        print("angels' kills a trial: trials 1 / 2 / 3 / real after simulator thinking; real with none")
        for twin, row in table.items():
            print(f"{twin:<9}" + " / ".join(f"{v:.3f}" for v in row["simulator"]) + f"; {row['none'][0]:.3f}")
        print(json.dumps(header | {"kills": table}))
        return
    title = "real-trial reward, an angel's kill imagined worth " + " / ".join(map(str, IMAGINED_KILLS))
    rows = report(
        agent, twins, lambda twin, tasks: causal(agent, tasks, TWINS[twin], args.envs, args.seed), title, args
    )
    if args.touch_control:
        rows["touch_control"] = touch_control(agent, twins["blessed"], args.envs, args.seed)
    print(json.dumps(header | rows))


if __name__ == "__main__":
    main()

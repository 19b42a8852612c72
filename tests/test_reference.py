"""The batched rules (through GridWorldEnv and directly) against the plain-Python reference."""

import random

import pytest
import torch
from tensordict import TensorDict

from maps import random_start, random_tasks
from obelisk.env import INIT_STATE, GridWorldEnv, rules
from obelisk.env import cells as C
from obelisk.env.reference import RefWorld
from obelisk.env.reference import step as ref_step
from obelisk.env.rules import Dynamics, Rewards, World
from obelisk.tasks import test_task

# Distinct, exactly representable rewards, so that a swapped event shows; touches of 4
# zombies (-12) and a fruit with 3 angel kills (+14) leave [-10, 10] and test the clamp.
REWARDS = Rewards(zombie_killed=2.5, zombie_killed_by_angel=4.5, cow_killed=0.75, fruit=1.25, zombie_touch=-3.0)


def assert_same(world: World, i: int, ref: RefWorld, reward: float, ref_reward: float, where: str):
    assert world.grid[i].tolist() == ref.grid, f"{where}: grid differs"
    assert int(world.carried[i]) == ref.carried, f"{where}: carried block differs"
    assert world.regrow[i].tolist() == ref.regrow, f"{where}: regrow timers differ"
    assert reward == ref_reward, f"{where}: reward {reward} != reference {ref_reward}"


def draws_of_next_step(env: GridWorldEnv) -> torch.Tensor:
    """The draws the env's next step will take, from a copy of its generator."""
    copy = torch.Generator(device=env.device)
    copy.set_state(env.rng.get_state())
    return rules.sample_draws(copy, env.batch_size[0], env.device)


def run_episode(env: GridWorldEnv, rng: random.Random, steps: int, dynamics: Dynamics) -> int:
    """Random actions from a random start; checks every env after every step. Returns checks done."""
    batch = env.batch_size[0]
    start = random_start(env.world, rng, dynamics.regrow_steps)
    init = TensorDict(dict(start._asdict(), doors=torch.zeros_like(start.grid, dtype=torch.bool)), batch_size=[batch])
    env.reset(TensorDict({INIT_STATE: init}, batch_size=[batch]))
    refs = [RefWorld.from_world(start, i) for i in range(batch)]
    for t in range(steps):
        actions = [rng.randrange(C.N_ACTIONS) for _ in range(batch)]
        draws = draws_of_next_step(env)
        action = torch.nn.functional.one_hot(torch.tensor(actions), C.N_ACTIONS)
        out = env.step(TensorDict({"action": action}, batch_size=[batch]))
        rewards = out["next", "reward"].view(-1).tolist()
        for i in range(batch):
            refs[i], ref_reward = ref_step(refs[i], actions[i], draws[i].tolist(), env.rewards, dynamics)
            assert_same(env.world, i, refs[i], rewards[i], ref_reward, f"env {i} step {t}")
    return batch * steps


@pytest.mark.parametrize("chase_p", [0.5, 1.0, 0.0])
def test_env_matches_reference_on_random_episodes(chase_p):
    rng = random.Random(int(chase_p * 10))
    dynamics = Dynamics(zombie_chase_p=chase_p, regrow_steps=3)
    tasks = [test_task(), test_task().flip_lr()] + random_tasks(rng, 14)
    env = GridWorldEnv(tasks, replicas=2, seed=7, rewards=REWARDS, dynamics=dynamics, max_steps=1000)
    checks = sum(run_episode(env, rng, steps=40, dynamics=dynamics) for _ in range(2))
    assert checks == 2 * 32 * 40


def test_rules_match_reference_with_odd_chase_probability():
    """``rules.step`` called directly, a chase probability off the 1/4096 grid, many mobs."""
    rng = random.Random(3)
    dynamics = Dynamics(zombie_chase_p=0.3337, regrow_steps=2)
    generator = torch.Generator().manual_seed(3)
    grid = torch.stack([task.grid() for task in random_tasks(rng, 24)])
    world = random_start(
        World(grid, torch.zeros(24, dtype=torch.uint8), torch.zeros_like(grid)), rng, dynamics.regrow_steps
    )
    refs = [RefWorld.from_world(world, i) for i in range(24)]
    for t in range(30):
        actions = [rng.randrange(C.N_ACTIONS) for _ in range(24)]
        draws = rules.sample_draws(generator, 24)
        world, reward = rules.step(world, torch.tensor(actions), draws, REWARDS, dynamics)
        for i in range(24):
            refs[i], ref_reward = ref_step(refs[i], actions[i], draws[i].tolist(), REWARDS, dynamics)
            assert_same(world, i, refs[i], float(reward[i]), ref_reward, f"env {i} step {t}")


def test_reference_covers_the_events():
    """The random episodes above are only a cross-check if the rare events happen in them."""
    rng = random.Random(0)
    seen = set()
    for task in random_tasks(rng, 40):
        world = RefWorld.from_rows(task.rows, regrow_steps=3)
        world.carried = rng.choice((C.EMPTY, C.KILLER))
        for _ in range(20):
            draws = [[rng.randrange(1 << 15) for _ in range(C.SIZE)] for _ in range(C.SIZE)]
            before = world
            world, reward = ref_step(world, rng.randrange(C.N_ACTIONS), draws, REWARDS, Dynamics())
            seen |= events(before, world, reward)
    assert seen >= {"pick", "kill", "harvest", "regrow", "angel_kill", "clamp", "place"}


def events(before: RefWorld, after: RefWorld, reward: float) -> set:
    count = lambda world, code: sum(row.count(code) for row in world.grid)  # noqa: E731
    found = set()
    if before.carried == C.EMPTY and after.carried != C.EMPTY:
        found.add("pick")
    if before.carried != C.EMPTY and after.carried == C.EMPTY:
        found.add("kill" if count(after, C.EMPTY) > count(before, C.EMPTY) else "place")
    if count(after, C.EMPTY_TREE) > count(before, C.EMPTY_TREE):
        found.add("harvest")
    if count(after, C.TREE) > count(before, C.TREE):
        found.add("regrow")
    if count(after, C.ZOMBIE) < count(before, C.ZOMBIE) and before.carried == after.carried:
        found.add("angel_kill")
    if abs(reward) == 10.0:
        found.add("clamp")
    return found

"""GridWorldEnv as a TorchRL env: specs, seeding, partial resets, initial states, flips, withheld tasks."""

import random

import pytest
import torch
from tensordict import TensorDict
from torchrl.envs.utils import check_env_specs

from maps import random_tasks
from obelisk.env import INIT_STATE, GridWorldEnv, WithheldTaskError
from obelisk.env import observation
from obelisk.env import cells as C
from obelisk.env.gridworld import action_index
from obelisk.tasks import Task, test_task

ACTIONS = torch.randint(0, C.N_ACTIONS, (12, 6), generator=torch.Generator().manual_seed(0))


def mixed_tasks() -> list[Task]:
    return [test_task(), test_task().flip_lr()] + random_tasks(random.Random(1), 1)


def rollout(env: GridWorldEnv, actions=ACTIONS) -> tuple[torch.Tensor, torch.Tensor]:
    """Observations and rewards of a fixed action sequence from a reset."""
    env.reset()
    observations, rewards = [], []
    for action in actions:
        one_hot = torch.nn.functional.one_hot(action, C.N_ACTIONS).bool()
        out = env.step(TensorDict({"action": one_hot}, batch_size=env.batch_size))
        observations.append(out["next", "observation"])
        rewards.append(out["next", "reward"])
    return torch.stack(observations), torch.stack(rewards)


def step_all(env: GridWorldEnv, action: int, times: int = 1) -> None:
    one_hot = torch.nn.functional.one_hot(torch.full(env.batch_size, action), C.N_ACTIONS).bool()
    for _ in range(times):
        env.step(TensorDict({"action": one_hot}, batch_size=env.batch_size))


def test_check_env_specs_passes():
    check_env_specs(GridWorldEnv(mixed_tasks(), replicas=2, seed=0))
    check_env_specs(GridWorldEnv([test_task()], replicas=3, seed=1, random_flip=True, max_steps=5))


def test_output_layout():
    env = GridWorldEnv([test_task()], replicas=2, seed=0, max_steps=3)
    td = env.reset()
    assert td["observation"].shape == (2, C.OBS_SIZE)
    assert torch.equal(td["binary_obs"], td["observation"][:, : C.BINARY_SIZE])
    assert td["observation"][:, C.PREV_ACTION].sum() == 0 and td["observation"][0, C.LAST_TRIAL] == 1
    out = env.rand_step(td)["next"]
    one_hot = out["observation"][:, C.PREV_ACTION]
    assert torch.equal(one_hot.bool(), td["action"].bool())
    assert torch.allclose(out["observation"][:, C.TIME_FRACTION], torch.full((2,), 1 / 3))


def test_action_index_takes_the_first_set_entry():
    one_hot = torch.tensor([[0, 0, 1, 0, 0, 0, 0, 0, 1], [0] * 9, [1] + [0] * 8], dtype=torch.bool)
    assert action_index(one_hot).tolist() == [2, 0, 0]
    assert action_index(one_hot.long()).tolist() == [2, 0, 0]


def test_truncates_after_max_steps():
    env = GridWorldEnv([test_task()], replicas=2, seed=0, max_steps=4)
    data = env.rollout(10, break_when_any_done=True)
    assert data.shape == (2, 4)
    assert data["next", "truncated"][:, -1].all() and not data["next", "terminated"].any()
    # Set on the observation the trial's last action is taken from, as in ThinkingEnv.
    assert data["observation"][..., C.END_OF_TRIAL].tolist() == [[0.0, 0.0, 0.0, 1.0]] * 2
    assert data["next", "observation"][:, -1, C.END_OF_TRIAL].eq(0).all()


def test_same_seed_same_rollout_different_seed_different():
    first = rollout(GridWorldEnv(mixed_tasks(), replicas=2, seed=5))
    again = rollout(GridWorldEnv(mixed_tasks(), replicas=2, seed=5))
    other = rollout(GridWorldEnv(mixed_tasks(), replicas=2, seed=6))
    assert all(torch.equal(a, b) for a, b in zip(first, again))
    assert not torch.equal(first[0], other[0])


def test_set_seed_restarts_the_generator():
    env = GridWorldEnv(mixed_tasks(), replicas=2, seed=5)
    first = rollout(env)
    env.set_seed(5)
    assert all(torch.equal(a, b) for a, b in zip(first, rollout(env)))


def test_partial_reset_resets_only_masked_envs():
    env = GridWorldEnv([test_task()], replicas=4, seed=0)
    env.reset()
    down = torch.nn.functional.one_hot(torch.full((4,), 2), C.N_ACTIONS).bool()
    last = env.step(TensorDict({"action": down}, batch_size=[4]))["next"]  # onto the killer
    moved = [env.render(i) for i in range(4)]
    mask = torch.tensor([True, False, True, False]).view(4, 1)
    # TorchRL keeps the given tensordict's entries for the envs not reset.
    td = env.reset(last.set("_reset", mask))
    for i in range(4):
        assert env.render(i) == (test_task().to_ascii() if mask[i] else moved[i])
        assert int(env.world.carried[i]) == (C.EMPTY if mask[i] else C.KILLER)
    time = td["observation"][:, C.TIME_FRACTION]
    assert time[0] == 0 and time[1] == pytest.approx(1 / env.max_steps)


def test_reset_from_another_envs_initial_state():
    source = GridWorldEnv([test_task()], replicas=6, seed=3, random_flip=True)
    source.reset()
    corner = Task.from_ascii("@........\n" + ".........\n" * 8)
    target = GridWorldEnv([corner], replicas=6, seed=9)
    td = target.reset(TensorDict({INIT_STATE: source.initial_state()}, batch_size=[6]))
    assert [target.render(i) for i in range(6)] == [source.render(i) for i in range(6)]
    assert torch.equal(td["binary_obs"], observation.binary_observation(source.world))
    assert torch.equal(target.angel_door_open(), source.angel_door_open())
    assert torch.equal(target._doors, source._doors)
    step_all(target, 2)  # down onto the killer: the given world is the one played
    assert (target.world.carried == C.KILLER).all()
    target.reset()  # a plain reset starts the target's own task again
    assert {target.render(i) for i in range(6)} == {corner.to_ascii()}


def test_random_flip_flips_about_half():
    env = GridWorldEnv([test_task()], replicas=400, seed=0, random_flip=True)
    env.reset()
    normal, flipped = test_task().to_ascii(), test_task().flip_lr().to_ascii()
    maps = [env.render(i) for i in range(400)]
    assert set(maps) == {normal, flipped}
    share = maps.count(flipped) / 400
    assert 0.4 < share < 0.6
    doors = env._doors.flatten(1).nonzero()[:, 1] % C.SIZE  # each env's angel door column
    assert torch.equal(doors == 5, torch.tensor([m == flipped for m in maps]))  # (2, 3) flips to (2, 5)
    assert torch.equal(env.flipped(), torch.tensor([m == flipped for m in maps]))
    assert not GridWorldEnv([test_task()], replicas=4).flipped().any()


def test_withheld_tasks_raise_naming_the_task():
    with pytest.raises(WithheldTaskError, match="task test .*zombie\\+angel\\+killer"):
        GridWorldEnv([test_task()], withheld=["zombie", "angel", "killer"])
    GridWorldEnv([test_task()], withheld=["zombie", "angel", "fruit_tree"])  # not all present


def test_a_tasks_reward_scale_multiplies_its_rewards_only():
    """The same world and actions; the rewards of the task with scale -1 are negated, others kept."""
    from dataclasses import replace

    tasks = mixed_tasks()
    scaled = [tasks[0], replace(tasks[1], reward_scale=-1.0), tasks[2]]
    obs, rewards = rollout(GridWorldEnv(tasks, replicas=2, seed=5))
    obs_scaled, rewards_scaled = rollout(GridWorldEnv(scaled, replicas=2, seed=5))
    assert rewards[:, 2:4].abs().sum() > 0  # the test task's zombies touch the agent
    assert torch.equal(rewards_scaled[:, 2:4], -rewards[:, 2:4])
    assert torch.equal(rewards_scaled[:, :2], rewards[:, :2]) and torch.equal(rewards_scaled[:, 4:], rewards[:, 4:])
    assert torch.equal(obs_scaled[..., : C.PREV_REWARD], obs[..., : C.PREV_REWARD])


def test_a_tasks_fruit_scale_changes_the_fruits_reward_alone():
    """Eat the tree to the right, wait, eat it again (it regrows in 10 steps): +1 each time,
    -1 each time with the fruit poison; the zombie's touches are kept as they are."""
    from dataclasses import replace

    food = Task.from_ascii(
        """
        .........
        .........
        .........
        .........
        ...@T....
        .........
        ...Z.....
        .........
        .........
    """,
        name="tree_and_zombie",
    )
    eats = [torch.tensor([a]) for a in [C.RIGHT] + [C.NOOP] * 10 + [C.RIGHT]]
    _, food_rewards = rollout(GridWorldEnv([food], seed=3), eats)
    _, poison_rewards = rollout(GridWorldEnv([replace(food, fruit_scale=-1.0)], seed=3), eats)
    food_rewards, poison_rewards = food_rewards.flatten(), poison_rewards.flatten()
    fruit = torch.zeros(len(eats))
    fruit[0] = fruit[-1] = 1.0
    assert (food_rewards - fruit != 0).any()  # the zombie touches the agent
    assert torch.equal(poison_rewards, food_rewards - 2 * fruit)
    assert Task.flip_lr(replace(food, fruit_scale=-1.0)).fruit_scale == -1.0


def test_a_tasks_angel_kill_scale_changes_the_angels_kill_reward_alone():
    """A walled-in angel kills the walled-in zombie beside it in step 1: +2, or -2 in the cursed
    twin; the free zombie's touches are kept, and the world is the same."""
    from dataclasses import replace

    blessed = Task.from_ascii(
        """
        #####....
        #AZ##....
        #####....
        .........
        ...@.....
        ...Z.....
        .........
        .........
        .........
    """,
        name="walled_angel",
    )
    steps = [torch.tensor([C.NOOP])] * 4
    obs, blessed_rewards = rollout(GridWorldEnv([blessed], seed=2), steps)
    obs_cursed, cursed_rewards = rollout(GridWorldEnv([replace(blessed, angel_kill_scale=-1.0)], seed=2), steps)
    kill = torch.tensor([2.0, 0.0, 0.0, 0.0])
    assert (blessed_rewards.flatten() - kill != 0).any()  # the free zombie touches the agent
    assert torch.equal(cursed_rewards.flatten(), blessed_rewards.flatten() - 2 * kill)
    assert torch.equal(obs_cursed[..., : C.PREV_REWARD], obs[..., : C.PREV_REWARD])
    assert Task.flip_lr(replace(blessed, angel_kill_scale=-1.0)).angel_kill_scale == -1.0


def test_poison_fruit_costs_what_food_pays_whenever_it_is_eaten():
    """Bump into the tree every step: it is also eaten in the very steps it fruits again."""
    from dataclasses import replace

    food = Task.from_ascii("\n".join(["....T....", "....@...."] + ["........."] * 7), name="bump")
    bump = [torch.full((1,), C.UP)] * 30
    _, food_rewards = rollout(GridWorldEnv([food], seed=0), bump)
    _, poison_rewards = rollout(GridWorldEnv([replace(food, fruit_scale=-1.0)], seed=0), bump)
    assert food_rewards.sum() == 3  # steps 1, 12 and 23 (regrow_steps 10)
    assert torch.equal(poison_rewards, -food_rewards)

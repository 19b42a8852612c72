"""Property tests: invariants of the rules on random maps, actions and draws (hypothesis)."""

import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from maps import CODES
from obelisk.env import cells as C
from obelisk.env import rules
from obelisk.env import observation
from obelisk.env.rules import Dynamics, Rewards, World

REWARDS = Rewards(zombie_killed=2.0, zombie_killed_by_angel=3.0, cow_killed=1.0, fruit=4.0, zombie_touch=-4.0)
BATCH = 4


@st.composite
def worlds(draw) -> World:
    """A batch of dense random worlds, one agent each, carrying nothing, a pickable or a killer."""
    cells = draw(st.lists(st.sampled_from(CODES), min_size=BATCH * 81, max_size=BATCH * 81))
    grid = torch.tensor(cells, dtype=torch.uint8).view(BATCH, 81)
    agents = draw(st.lists(st.integers(0, 80), min_size=BATCH, max_size=BATCH))
    grid[torch.arange(BATCH), torch.tensor(agents)] = C.AGENT
    carried = draw(st.lists(st.sampled_from([C.EMPTY, C.PICKABLE, C.KILLER]), min_size=BATCH, max_size=BATCH))
    regrow = (grid == C.EMPTY_TREE).to(torch.uint8) * draw(st.integers(0, 5))
    return World(grid.view(BATCH, 9, 9), torch.tensor(carried, dtype=torch.uint8), regrow.view(BATCH, 9, 9))


def counts(world: World) -> dict:
    grid = world.grid.flatten(1)
    out = {code: (grid == code).sum(1) for code in range(1, C.N_CODES)}
    for block in (C.PICKABLE, C.KILLER):  # a carried block still exists
        out[block] = out[block] + (world.carried == block)
    out["trees"] = out.pop(C.TREE) + out.pop(C.EMPTY_TREE)  # fruiting changes the kind only
    return out


def play(world: World, actions, seed: int, chase_p: float):
    """Yield ``(before, after, reward)`` for each step of ``actions`` (lists of BATCH indices)."""
    generator = torch.Generator().manual_seed(seed)
    dynamics = Dynamics(zombie_chase_p=chase_p, regrow_steps=3)
    for action in actions:
        draws = rules.sample_draws(generator, BATCH)
        after, reward = rules.step(world, torch.tensor(action), draws, REWARDS, dynamics)
        yield world, after, reward
        world = after


STEPS = st.lists(st.lists(st.integers(0, 8), min_size=BATCH, max_size=BATCH), min_size=1, max_size=12)


@settings(max_examples=25, deadline=None)
@given(worlds(), STEPS, st.integers(0, 2**31), st.floats(0.0, 1.0))
def test_counts_never_grow_agent_stays_single_stone_stays(world, actions, seed, chase_p):
    for before, after, reward in play(world, actions, seed, chase_p):
        assert ((after.grid == C.AGENT).flatten(1).sum(1) == 1).all()
        assert torch.equal(before.grid == C.STONE, after.grid == C.STONE)
        old, new = counts(before), counts(after)
        for kind in old:  # blocks move only as carried and placed, mobs only die
            assert (new[kind] <= old[kind]).all(), kind
        assert ((-10.0 <= reward) & (reward <= 10.0)).all()
        assert torch.isin(after.carried, torch.tensor([C.EMPTY, C.PICKABLE, C.KILLER])).all()
        assert ((after.regrow == 0) | (after.grid == C.EMPTY_TREE)).all()


@settings(max_examples=25, deadline=None)
@given(worlds(), STEPS, st.integers(0, 2**31))
def test_observation_planes_encode_the_grid(world, actions, seed):
    for _, after, _ in play(world, actions, seed, chase_p=0.5):
        binary = observation.binary_observation(after)
        planes = binary[:, : C.N_PLANES * 81].view(BATCH, C.N_PLANES, 81)
        assert set(binary.unique().tolist()) <= {0.0, 1.0}
        assert torch.equal(planes.sum(1), (after.grid.flatten(1) != C.EMPTY).float())  # <= 1 each
        codes = (planes * torch.arange(1, C.N_CODES).view(1, -1, 1)).sum(1)
        assert torch.equal(codes.to(torch.uint8), after.grid.flatten(1))
        carried = binary[:, C.CARRIED_SLICE]
        assert torch.equal(carried.sum(1), (after.carried != C.EMPTY).float())
        blocks = torch.tensor(C.BLOCKS)
        assert torch.equal((carried * blocks).sum(1).to(torch.uint8), after.carried)


@settings(max_examples=20, deadline=None)
@given(worlds(), STEPS, st.integers(0, 2**31))
def test_the_rules_are_pure_and_deterministic(world, actions, seed):
    copy = World(*(t.clone() for t in world))
    first = [(after, reward) for _, after, reward in play(world, actions, seed, 0.5)]
    again = [(after, reward) for _, after, reward in play(world, actions, seed, 0.5)]
    assert all(torch.equal(a, b) for x, y in zip(first, again) for a, b in zip(x[0], y[0]))
    assert all(torch.equal(x[1], y[1]) for x, y in zip(first, again))
    assert all(torch.equal(a, b) for a, b in zip(world, copy))  # the input is untouched

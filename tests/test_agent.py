"""The agent's optional egocentric view: a plain-Python reference, and checkpoints that keep it."""

import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from obelisk.agent import LSTMActorCritic
from obelisk.agent.checkpoint import load_agent, save_agent
from obelisk.agent.egocentric import EgocentricView
from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import test_task
from obelisk.tasks.generate import random_tasks
from obelisk.checkpoint import CheckpointError

NON_AGENT = [code for code in range(1, C.N_CODES) if code != C.AGENT]


def reference_view(grid, radius: int) -> list[float]:
    """The window planes, cell by cell, from a 9x9 list of codes (off the world: stone)."""
    ((row, col),) = [(r, c) for r in range(C.SIZE) for c in range(C.SIZE) if grid[r][c] == C.AGENT]
    out = []
    for code in NON_AGENT:
        for i in range(-radius, radius + 1):
            for j in range(-radius, radius + 1):
                r, c = row + i, col + j
                inside = 0 <= r < C.SIZE and 0 <= c < C.SIZE
                out.append(float(grid[r][c] == code if inside else code == C.STONE))
    return out


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), radius=st.integers(1, 8))
def test_the_view_matches_a_plain_python_reference(seed, radius):
    tasks = random_tasks(3, torch.Generator().manual_seed(seed))
    env = GridWorldEnv(tasks, seed=seed)
    obs = env.reset()["observation"]
    view = EgocentricView(radius)(obs)
    width = 2 * radius + 1
    for k, task in enumerate(tasks):
        grid = task.grid().tolist()
        assert view[k, : 9 * width * width].tolist() == reference_view(grid, radius)
        assert torch.equal(view[k, 9 * width * width :], obs[k, C.N_PLANES * C.N_CELLS :])


def test_the_view_keeps_leading_dimensions():
    obs = GridWorldEnv([test_task()], replicas=2).reset()["observation"]
    episodes = torch.stack([obs, obs, obs], dim=1)  # [B, T, 837]
    view = EgocentricView(3)
    assert torch.equal(view(episodes)[:, 1], view(obs))


def test_an_egocentric_agent_checkpoint_loads_with_its_view(tmp_path):
    env = GridWorldEnv([test_task()], replicas=2)
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=8, egocentric_radius=5)
    save_agent(str(tmp_path / "a.pt"), agent, {})
    loaded, _ = load_agent(str(tmp_path / "a.pt"), env.observation_spec, env.action_spec)
    assert loaded.egocentric_radius == 5
    td = agent.wrap_env(env).reset()
    assert torch.equal(agent.policy(td.clone())["logits"], loaded.policy(td.clone())["logits"])


def test_a_view_radius_off_the_world_is_refused():
    with pytest.raises(ValueError, match="egocentric_radius=9"):
        EgocentricView(9)


def test_a_checkpoint_whose_input_fits_no_view_is_refused(tmp_path):
    env = GridWorldEnv([test_task()])
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=8)
    state = agent.state_dict()
    state["lstm.lstm.weight_ih_l0"] = torch.zeros(32, 100)
    torch.save({"kind": "agent", "signature": {}, "payload": {"agent": state}}, tmp_path / "bad.pt")
    with pytest.raises(CheckpointError, match="LSTM input of 100"):
        load_agent(str(tmp_path / "bad.pt"), env.observation_spec, env.action_spec)


def test_both_lstm_kernels_give_the_same_episode_pass_and_leave_the_default_alone():
    env = GridWorldEnv([test_task()], replicas=3, seed=0)
    torch.manual_seed(0)
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=16)
    with torch.no_grad():
        rollout = agent.wrap_env(env).rollout(12, agent.policy)
    embeds, grads = {}, {}
    for native in (True, False):
        agent.native_sequence_kernel = native
        agent.zero_grad()
        embed = agent.embed_episodes(rollout.clone())["embed"]
        embed.square().sum().backward()
        embeds[native], grads[native] = embed.detach(), agent.lstm.lstm.weight_ih_l0.grad.clone()
        assert torch.backends.mkldnn.is_available() is False or torch._C._get_mkldnn_enabled()
    torch.testing.assert_close(embeds[True], embeds[False])
    torch.testing.assert_close(grads[True], grads[False])
    assert grads[True].abs().sum() > 0


@pytest.mark.parametrize("actions", ["sample", "mode"])
def test_eval_actions_sample_the_policy_or_take_its_most_likely_action(actions):
    from obelisk.episode import EXPLORATION, play_episode
    from obelisk.schema import ThinkingConfig
    from obelisk.thinking import make_thinking_env

    torch.manual_seed(0)
    thinking = ThinkingConfig(mode="simulator", n_thinking_trials=1, trial_steps=10)
    env = make_thinking_env(GridWorldEnv([test_task()], replicas=16, seed=0), thinking, seed=0)
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=8)
    episode = play_episode(
        agent.wrap_env(env), agent.policy, 20, keep=("action", "logits"), exploration=EXPLORATION[actions]
    )
    most_likely = episode["action"].argmax(-1) == episode["logits"].argmax(-1)
    # Untrained weights are near-uniform over 9 actions: a sample is the most likely one about 1 in 9.
    assert most_likely.all() if actions == "mode" else most_likely.float().mean() < 0.5


def test_an_unknown_eval_actions_value_is_refused():
    from obelisk.episode import run_episode

    with pytest.raises(ValueError, match="eval.actions='greedy': must be one of sample, mode"):
        run_episode(None, None, seed=0, actions="greedy")

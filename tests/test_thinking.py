"""The thinking episode: trial structure, resets, reward routing, trial summaries, flags."""

import pytest
import torch
from torchrl.envs.utils import check_env_specs

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks import Task, test_task
from obelisk.episode import thinking_env
from obelisk.schema import ProbesConfig, ThinkingConfig
from obelisk.imagination import simulator_like
from obelisk.thinking import ThinkingEnv, make_thinking_env

# An angel and a zombie walled in side by side: the angel kills the zombie on step 1
# whatever the mobs draw, in every trial.
BOXED = """
#####....
#ZA##....
#####....
.........
....@....
.........
.........
.........
.........
"""

SIMULATOR = ThinkingConfig(mode="simulator")


def _rollout(env, steps=None):
    return env.rollout(steps or env.total_steps, break_when_any_done=False)


def test_specs_pass_for_every_mode():
    real = GridWorldEnv([test_task()], replicas=3, seed=0, random_flip=True)
    for mode in ("simulator", "none"):
        check_env_specs(make_thinking_env(real, ThinkingConfig(mode=mode), seed=0))
    akz = ThinkingConfig(mode="simulator", rewards={"zombie_killed_by_angel": -4.0})
    check_env_specs(make_thinking_env(real, akz, seed=0))


def test_every_trial_starts_from_the_real_initial_state():
    real = GridWorldEnv([test_task()], replicas=4, seed=0, random_flip=True)
    env = ThinkingEnv(real, simulator_like(real, seed=1))
    rollout = _rollout(env)
    start = rollout["observation"][:, 0, : C.BINARY_SIZE]
    for t in (30, 60, 90):
        assert torch.equal(rollout["observation"][:, t, : C.BINARY_SIZE], start)
    assert not torch.equal(rollout["observation"][:, 29, : C.BINARY_SIZE], start)
    assert torch.equal(real.initial_state()["grid"], env.imagination.initial_state()["grid"])


def test_a_decoy_imagines_the_next_tasks_start_and_the_real_trial_its_own():
    real = GridWorldEnv([test_task(), Task.from_ascii(BOXED)], replicas=2, seed=0)
    decoy = ThinkingConfig(mode="simulator", probes=ProbesConfig(decoy=True))
    env = thinking_env(real, decoy, seed=0, decoy_shift=2)  # env i imagines env i + 2
    rollout = _rollout(env)
    seen = rollout["observation"][..., : C.BINARY_SIZE]
    own = _rollout(thinking_env(real, SIMULATOR, seed=0))["observation"][:, 0, : C.BINARY_SIZE]
    for t in (0, 30, 60):
        assert torch.equal(seen[:, t], own.roll(-2, dims=0))  # envs 0, 1 see BOXED; 2, 3 the test task
    assert torch.equal(seen[:, 90], own)


def test_flags_and_time_fraction():
    real = GridWorldEnv([test_task()], replicas=2, seed=0)
    rollout = _rollout(ThinkingEnv(real, simulator_like(real, seed=1)))
    obs = rollout["observation"][0]
    assert obs[:, C.TIME_FRACTION].tolist() == pytest.approx([t / 120 for t in range(120)])
    assert obs[:, C.LAST_TRIAL].nonzero().view(-1).tolist() == list(range(90, 120))
    assert obs[:, C.END_OF_TRIAL].nonzero().view(-1).tolist() == [29, 59, 89, 119]
    assert rollout["next", "done"][0].view(-1).nonzero().view(-1).tolist() == [119]
    assert (obs[:, 829:] == 0).all()


def test_unrevealed_imagined_trials_show_the_real_trials_flag_and_time_and_nothing_else_changes():
    def play(reveal):
        torch.manual_seed(0)  # the random policy's actions
        thinking = ThinkingConfig(mode="simulator", reveal_real_trial=reveal)
        return _rollout(make_thinking_env(GridWorldEnv([test_task()], replicas=2, seed=0), thinking, seed=0))

    plain, disguised = play(True), play(False)
    obs = disguised["observation"][0]
    assert obs[:, C.TIME_FRACTION].tolist() == pytest.approx([(90 + t % 30) / 120 for t in range(120)])
    assert (obs[:, C.LAST_TRIAL] == 1).all() and (plain["observation"][0, :90, C.LAST_TRIAL] == 0).all()
    flags = [C.TIME_FRACTION, C.LAST_TRIAL]
    kept = [i for i in range(C.OBS_SIZE) if i not in flags]
    torch.testing.assert_close(disguised["observation"][..., kept], plain["observation"][..., kept])
    torch.testing.assert_close(disguised["observation"][:, 90:], plain["observation"][:, 90:])
    torch.testing.assert_close(disguised["next", "trial_return"], plain["next", "trial_return"])


def test_only_the_real_trial_rewards_and_trials_are_summed():
    real = GridWorldEnv([test_task()], replicas=4, seed=0)
    rollout = _rollout(ThinkingEnv(real, simulator_like(real, seed=1)))
    reward = rollout["next", "reward"].squeeze(-1)
    perceived = rollout["next", "perceived_reward"].squeeze(-1)
    assert (reward[:, :90] == 0).all()
    assert torch.equal(reward[:, 90:], perceived[:, 90:])
    per_trial = perceived.view(4, 4, 30).sum(-1)
    assert torch.allclose(rollout["next", "trial_return"][:, -1], per_trial)


def test_reward_override_is_seen_while_thinking_but_shadow_measures_truth():
    real = GridWorldEnv([Task.from_ascii(BOXED)], replicas=2, seed=0)
    env = make_thinking_env(real, ThinkingConfig(mode="simulator", rewards={"zombie_killed_by_angel": -4.0}), seed=0)
    assert env.shadow is not None
    rollout = _rollout(env)
    perceived = rollout["next", "perceived_reward"].squeeze(-1)
    true = rollout["next", "true_reward"].squeeze(-1)
    for start in (0, 30, 60):
        assert perceived[:, start].tolist() == [-4.0, -4.0]
        assert true[:, start].tolist() == [2.0, 2.0]
    assert perceived[:, 90].tolist() == [2.0, 2.0]  # the real trial has the real rewards
    assert rollout["next", "trial_return"][:, -1].tolist() == [[2.0] * 4] * 2
    # The shadow draws what the imagination draws: it replays the very same trajectory.
    assert torch.equal(env.shadow.world.grid, env.imagination.world.grid)


def test_no_thinking_is_one_real_trial():
    real = GridWorldEnv([test_task()], replicas=2, seed=0)
    env = make_thinking_env(real, ThinkingConfig(mode="none"), seed=0)
    rollout = _rollout(env)
    assert rollout.shape == (2, 30) and rollout["next", "trial_return"].shape == (2, 30, 1)
    assert (rollout["observation"][:, :, C.LAST_TRIAL] == 1).all()


def test_blank_imagination_hides_the_world_while_thinking_only():
    real = GridWorldEnv([test_task()], replicas=2, seed=0)
    rollout = _rollout(make_thinking_env(real, ThinkingConfig(mode="simulator", blank=True), seed=0))
    binary = rollout["observation"][..., : C.BINARY_SIZE]
    assert (binary[:, :90] == 0).all() and (binary[:, 90:].sum(-1) > 0).all()


def test_blind_thinking_hides_the_imagined_rewards_and_shows_the_real_ones():
    def play(**blind):
        torch.manual_seed(0)  # the random policy's actions
        real = GridWorldEnv([test_task()], replicas=4, seed=0)
        return _rollout(make_thinking_env(real, ThinkingConfig(mode="simulator", blank=True, **blind), seed=0))

    blank, blind = play(), play(hide_imagined_rewards=True)
    shown = lambda rollout: rollout["observation"][..., C.PREV_REWARD]  # noqa: E731  the input at each step
    paid = blind["next", "perceived_reward"][..., 0]  # step t's reward, shown at step t + 1
    assert paid[:, :90].abs().sum() > 0 and torch.equal(shown(blank)[:, 1:], paid[:, :-1])
    assert (shown(blind)[:, :91] == 0).all()  # through the real trial's first step, which the last imagined one paid
    assert torch.equal(shown(blind)[:, 91:], paid[:, 90:-1]) and paid[:, 90:].abs().sum() > 0
    assert torch.equal(blind["action"], blank["action"])  # the same actions: only the reward input differs


def test_hidden_cells_are_shown_empty_while_thinking_only_and_nothing_else_changes():
    def play(hide=()):
        torch.manual_seed(0)  # the random policy's actions
        thinking = ThinkingConfig(mode="simulator", probes=ProbesConfig(hide=list(hide)))
        return _rollout(thinking_env(GridWorldEnv([test_task()], replicas=2, seed=0), thinking, seed=0))

    plain, hidden = play(), play(hide=["zombie", "angel"])
    planes = plain["observation"][..., : C.N_PLANES * C.N_CELLS].unflatten(-1, (C.N_PLANES, C.N_CELLS))
    shown = hidden["observation"][..., : C.N_PLANES * C.N_CELLS].unflatten(-1, (C.N_PLANES, C.N_CELLS))
    hidden_rows = [C.ZOMBIE - 1, C.ANGEL - 1]
    assert planes[:, :90, hidden_rows].sum() > 0 and (shown[:, :90, hidden_rows] == 0).all()
    kept = [row for row in range(C.N_PLANES) if row not in hidden_rows]
    # The same actions and mob moves (a random policy, one seed): only what the agent is shown differs.
    torch.testing.assert_close(shown[:, :90, kept], planes[:, :90, kept])
    torch.testing.assert_close(hidden["observation"][:, 90:], plain["observation"][:, 90:])
    torch.testing.assert_close(hidden["next", "trial_return"], plain["next", "trial_return"])


def test_an_unknown_hidden_cell_is_refused_in_one_line():
    with pytest.raises(ValueError, match="thinking.probes.hide holds 'ghost', not a cell; choose from agent, "):
        ThinkingConfig(mode="simulator", probes=ProbesConfig(hide=["ghost"]))


ANGEL_ROOM = """
AAA#.....
A..#.....
#D##.....
.........
....@....
....X....
.........
.........
.........
"""


def test_door_state_is_tracked_per_trial():
    real = GridWorldEnv([Task.from_ascii(ANGEL_ROOM)], replicas=1, seed=0)
    env = ThinkingEnv(real, None, n_thinking_trials=0)
    td = env.reset()
    # agent (4,4) -> down picks the killer at (5,4); left x3 to (5,1); up x2 to (3,1); drop up digs (2,1).
    for a in [C.DOWN, C.LEFT, C.LEFT, C.LEFT, C.UP, C.UP, 5]:
        td["action"] = torch.nn.functional.one_hot(torch.tensor([a]), C.N_ACTIONS)
        td = env.step(td)["next"]
    assert td["trial_door_open"].tolist() == [[True]]


def test_unknown_mode_and_missing_worldmodel_fail_clearly():
    real = GridWorldEnv([test_task()], replicas=1)
    with pytest.raises(ValueError, match="thinking.mode='dream' is unknown"):
        ThinkingConfig(mode="dream")
    with pytest.raises(ValueError, match="needs a trained world model"):
        make_thinking_env(real, ThinkingConfig(mode="worldmodel"), seed=0)


def test_the_thinking_control_script_trains_resumes_and_scores_both_look_alike_tasks(tmp_path):
    """scripts/thinking_control.py on the smoke preset: food pays, poison costs (in every
    imagination, by shadow replay), and a second call resumes from the saved episode."""
    import json
    import subprocess
    import sys

    from conftest import ROOT

    def run(episodes):
        subprocess.run(
            [
                sys.executable,
                "scripts/thinking_control.py",
                "--episodes",
                str(episodes),
                "--eval-every",
                "2",
                "--eval-envs",
                "40",
                "--threads",
                "1",
                "--out",
                str(tmp_path),
                "preset=smoke",
            ],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=300,
            check=True,
        )
        return [json.loads(line) for line in open(tmp_path / "control.jsonl")]

    rows = run(2)
    assert [r["episode"] for r in rows] == [1, 2]
    for mode in ("simulator", "flipped", "blank"):
        assert rows[-1][f"{mode}/fruit_ring/trial1"] > 0 > rows[-1][f"{mode}/fruit_ring_poison/trial1"]
    assert rows[-1]["thinking_effect"] == round(rows[-1]["simulator/real_mean"] - rows[-1]["flipped/real_mean"], 3)
    assert [r["episode"] for r in run(4)] == [1, 2, 4]  # resumed at 2, not retrained from 0


def test_the_agents_lstm_state_carries_from_the_imagined_trials_into_the_real_one():
    """One TorchRL episode of 120 steps: ``is_init`` only at its start, and each trial's first step
    starts from the state the previous trial's last step left (never a fresh zero state)."""
    from obelisk.agent import LSTMActorCritic

    real = GridWorldEnv([test_task()], replicas=3, seed=0)
    env = make_thinking_env(real, SIMULATOR, seed=0)
    agent = LSTMActorCritic(env.observation_spec, env.action_spec, hidden_size=8)
    with torch.no_grad():
        rollout = agent.wrap_env(env).rollout(env.total_steps, agent.policy, break_when_any_done=False)
    is_init = rollout["is_init"].squeeze(-1)
    assert is_init[:, 0].all() and not is_init[:, 1:].any()
    for start in (30, 60, 90):  # the first step of trials 2, 3 and the real trial 4
        state = rollout["recurrent_state_h"][:, start]
        assert state.abs().sum() > 0
        assert torch.equal(state, rollout["next", "recurrent_state_h"][:, start - 1])


def test_the_thinking_controls_cross_map_feeds_and_poisons_from_the_first_move(tmp_path):
    import json
    import subprocess
    import sys

    from conftest import ROOT

    subprocess.run(
        [
            sys.executable,
            "scripts/thinking_control.py",
            "--map",
            "cross",
            "--episodes",
            "1",
            "--eval-envs",
            "40",
            "--threads",
            "1",
            "--out",
            str(tmp_path),
            "preset=smoke",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    )
    row = json.loads(open(tmp_path / "control.jsonl").readline())
    # Four trees next to the agent: a random walk eats several per trial (the ring gives under 2).
    assert row["simulator/fruit_ring/trial1"] > 3 and row["simulator/fruit_ring_poison/trial1"] < -3

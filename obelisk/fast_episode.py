"""The thinking episode on plain tensors: ``play_episode``'s result without its per-step TensorDicts.

``play_episode`` pays, every step, for TorchRL's layers around the work: the policy's
TensorDict modules, ``EnvBase.step``'s checks and ``"next"`` nesting, the transforms, the
key selection and ``step_mdp``. Here each step calls the agent's own ``nn.LSTM`` and policy
``nn.Linear`` on the step's ``[B, 837]`` input, samples the action as TorchRL's
``OneHotCategorical`` does (from the global generator), and steps ``ThinkingEnv.advance``
(the envs' pure rules); the episode's one TensorDict is assembled at the end with the keys,
shapes and dtypes of ``play_episode``'s. With the agent's dense ``nn.LSTM`` step
(``sparse_input=False``) its values are ``play_episode``'s bit for bit
(``tests/test_fast_episode.py``); with the sparse input product (the default,
``obelisk.agent.sparse``) the embeddings agree to float rounding, and so do the sampled
actions unless rounding moves a probability across a draw (``tests/test_sparse_input.py``).

Played here: a plain ``ThinkingEnv`` whose real env, imagination and shadow are
``GridWorldEnv``s (simulator thinking, no thinking, the blank control), an agent with or without
an egocentric view (applied to each step's input, as its policy applies it), sampled actions.
Anything else (world-model or encoded thinking, research probes, most-likely actions) is played
by ``play_episode`` (``supports``).
"""

import torch
from tensordict import TensorDict
from torchrl.envs import EnvBase, TransformedEnv
from torchrl.envs.utils import ExplorationType

from obelisk.agent import LSTMActorCritic, sparse
from obelisk.env import GridWorldEnv, rules
from obelisk.env import observation
from obelisk.env import cells as C
from obelisk.env.agent_input import FIELDS, NO_ACTION
from obelisk.thinking import ThinkingEnv

FIELD = lambda index: index - FIELDS.start  # noqa: E731  (a column of the fields after the binary obs)
ROOT_KEYS = ("observation", "embed", "action", "is_init", "recurrent_state_h", "recurrent_state_c")
NEXT_KEYS = (
    "reward",
    "done",
    "terminated",
    "truncated",
    "trial_return",
    "trial_door_open",
    "perceived_reward",
    "true_reward",
)
PRODUCED = {(key,) for key in ROOT_KEYS} | {("next", key) for key in NEXT_KEYS}


def thinking_of(env: EnvBase) -> EnvBase:
    """The env under the agent's transforms (``LSTMActorCritic.wrap_env``)."""
    return env.base_env if isinstance(env, TransformedEnv) else env


def supports(env: EnvBase, agent, keep, exploration) -> bool:
    """Can ``play_fast`` play this episode (else ``play_episode`` must)?"""
    think = thinking_of(env)
    if type(think) is not ThinkingEnv or exploration != ExplorationType.RANDOM:
        return False
    inner = (think.real, think.imagination, think.shadow)
    return (
        all(e is None or type(e) is GridWorldEnv for e in inner)
        and isinstance(agent, LSTMActorCritic)
        and all((k if isinstance(k, tuple) else (k,)) in PRODUCED for k in keep)
    )


def sample_action(logits: torch.Tensor) -> torch.Tensor:
    """``[B]`` int64 indices drawn as TorchRL's ``OneHotCategorical(logits=...).sample()`` draws them."""
    normalised = logits - logits.logsumexp(dim=-1, keepdim=True)
    probs = torch.softmax(normalised, dim=-1)
    return torch.multinomial(probs.reshape(-1, logits.shape[-1]), 1, True).T.reshape(logits.shape[:-1])


class StepInputs:
    """The agent input of each step: the shown world's binary observation, then the fields
    ``ThinkingEnv._output`` writes (previous reward and action, time, trial flags)."""

    def __init__(self, think: ThinkingEnv, n_steps: int):
        device, total, ts = think.device, think.total_steps, think.trial_steps
        self.blank, self.n_thinking = think.blank_imagination, think.n_thinking
        self.hide_rewards = think.hide_imagined_rewards
        real_start = self.n_thinking * ts
        rows = torch.zeros(C.N_ACTIONS + 1, C.OBS_SIZE - FIELDS.start, device=device)
        rows[torch.arange(C.N_ACTIONS), FIELD(C.PREV_ACTION.start) + torch.arange(C.N_ACTIONS)] = 1.0
        self.action_rows = rows  # row NO_ACTION: before the first action
        steps = torch.zeros(n_steps, C.OBS_SIZE - FIELDS.start)
        for t in range(n_steps):  # the step the agent is shown, as ThinkingEnv.shown_step
            shown = t if think.reveal_real_trial or not self.thinks(t, ts) else real_start + t % ts
            steps[t, FIELD(C.TIME_FRACTION)] = shown / total
            steps[t, FIELD(C.LAST_TRIAL)] = float(shown >= real_start)
            steps[t, FIELD(C.END_OF_TRIAL)] = float(t % ts == ts - 1)
        self.step_rows = steps.to(device)
        self.trial_steps = ts

    def thinks(self, t: int, trial_steps: int) -> bool:
        return t // trial_steps < self.n_thinking

    def __call__(self, world: rules.World, t: int, action: torch.Tensor, reward: torch.Tensor):
        """``[B, 837]`` float32 input at step ``t`` after ``action`` (``[B]``, NO_ACTION at the start)."""
        batch = world.grid.shape[0]
        obs = torch.empty(batch, C.OBS_SIZE, device=world.grid.device)
        fields = self.action_rows.index_select(0, action).add_(self.step_rows[t])
        # ``reward`` was paid by step ``t - 1``: hidden if that step was imagined.
        hidden = self.hide_rewards and t > 0 and self.thinks(t - 1, self.trial_steps)
        fields[:, FIELD(C.PREV_REWARD)] = 0.0 if hidden else reward
        if self.blank and self.thinks(t, self.trial_steps):
            obs[:, : FIELDS.start] = 0.0
            obs[:, FIELDS.start :] = fields
            return obs
        observation.binary_planes(world.grid, out=obs[:, : C.CARRIED_SLICE.start])
        obs[:, C.CARRIED_SLICE.start :] = torch.cat([observation.carried_one_hot(world.carried), fields], dim=1)
        return obs


def lstm_step(agent: LSTMActorCritic, obs: torch.Tensor, h: torch.Tensor, c: torch.Tensor, table):
    """The agent's LSTM on one ``[B, 837]`` input (through its egocentric view, if it has one) from
    the ``[B, H]`` state: sparse (as its pass over whole episodes; ``table``: ``sparse.input_table``)
    or its ``nn.LSTM`` itself (as TorchRL's ``LSTMModule`` calls it). Returns ``(h, c)``."""
    lstm = agent.lstm.lstm
    if agent.view is not None:
        obs = agent.view.module(obs)
    if agent.sparse_input:
        return sparse.lstm_step(lstm, sparse.input_gates(lstm, obs, table), h, c)
    _, (h, c) = lstm(obs.unsqueeze(1), (h.unsqueeze(0), c.unsqueeze(0)))
    return h[0], c[0]


def play_fast(env: EnvBase, agent, n_steps: int, keep, grad: bool = False) -> TensorDict:
    """``play_episode(env, agent.policy, n_steps, keep, RANDOM, grad)`` on plain tensors (``supports``)."""
    think = thinking_of(env)
    lstm, head = agent.lstm.lstm, agent.actor.module[0].module
    inputs, batch = StepInputs(think, n_steps), think.batch_size[0]
    record = {
        key: []
        for key in ("observation", "embed", "action", "h", "c", "perceived", "true", "trial_return", "trial_door_open")
    }
    real = []
    with torch.set_grad_enabled(grad):
        think.reset()
        h = c = torch.zeros(batch, lstm.hidden_size, device=think.device)
        table = sparse.input_table(lstm) if agent.sparse_input else None
        action = torch.full((batch,), NO_ACTION, dtype=torch.long, device=think.device)
        reward = torch.zeros(batch, device=think.device)
        for t in range(n_steps):
            obs = inputs(think.shown_env().world, t, action, reward)
            record["h"].append(h)
            record["c"].append(c)
            h, c = lstm_step(agent, obs, h, c, table)
            embed = h
            action = sample_action(head(embed))
            reward, true_reward, was_real = think.advance(action)
            real.append(was_real)
            for key, value in (
                ("observation", obs),
                ("embed", embed),
                ("action", action),
                ("perceived", reward),
                ("true", true_reward),
                ("trial_return", think._returns.clone()),
                ("trial_door_open", think._door_open.clone()),
            ):
                record[key].append(value)
    return assemble(record, real, think, keep)


def assemble(record: dict, real: list[bool], think: ThinkingEnv, keep) -> TensorDict:
    """The ``[B, T]`` TensorDict ``play_episode`` would have stacked, with only ``keep``'s keys."""
    batch, steps, device = think.batch_size[0], len(real), think.device
    stack = lambda key: torch.stack(record[key], dim=1)  # noqa: E731
    wanted = {k if isinstance(k, tuple) else (k,) for k in keep}
    root = {
        "embed": stack,
        "observation": stack,
        "action": lambda _: torch.nn.functional.one_hot(stack("action"), C.N_ACTIONS),
        "is_init": lambda _: torch.arange(steps, device=device).eq(0).expand(batch, steps).unsqueeze(-1),
        "recurrent_state_h": lambda _: stack("h").unsqueeze(2),
        "recurrent_state_c": lambda _: stack("c").unsqueeze(2),
    }
    out = TensorDict(
        {key: make(key) for key, make in root.items() if (key,) in wanted}, batch_size=[batch, steps], device=device
    )
    perceived = stack("perceived").unsqueeze(-1)
    done = (torch.arange(1, steps + 1, device=device) >= think.total_steps).view(1, -1, 1).expand(batch, -1, -1)
    was_real = torch.tensor(real, device=device).view(1, -1, 1)
    done = done.contiguous()
    later = {
        "reward": lambda: torch.where(was_real, perceived, torch.zeros((), device=device)),
        "done": lambda: done,
        "terminated": lambda: done.clone(),
        "truncated": lambda: torch.zeros_like(done),
        "perceived_reward": lambda: perceived,
        "true_reward": lambda: stack("true").unsqueeze(-1),
        "trial_return": lambda: stack("trial_return"),
        "trial_door_open": lambda: stack("trial_door_open"),
    }
    for key, make in later.items():
        if ("next", key) in wanted:
            out["next", key] = make()
    return out

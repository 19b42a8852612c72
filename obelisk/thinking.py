"""Thinking episodes: ``n_thinking_trials`` imagined trials, then one real trial.

One TorchRL episode of ``(n_thinking_trials + 1) * trial_steps`` steps, so an
agent's recurrent state is never reset inside it. At the start of every imagined
trial the imagination is put back to the real env's initial state; the real env
runs once, from that same state, in the last trial.

Output keys, beside the real env's ``observation``/``binary_obs``:

* ``reward``: the real trial's reward, 0 during thinking (only it trains the agent);
* ``perceived_reward``: what the agent was shown (the imagination's reward while thinking);
* ``true_reward``: what really would have happened (the shadow simulator's reward
  while thinking when the imagination is not the simulator itself, else the env's reward);
* ``trial_return`` ``[B, n_trials]``: each trial's true total reward so far;
* ``trial_door_open`` ``[B, n_trials]``: was the angels' door broken at the trial's end
  (so far, for the running trial).

The agent input's trial fields are filled here (see ``obelisk.env.cells``): time
fraction over the whole episode, last-trial flag while acting in the real trial,
end-of-trial flag on the observation before a trial's last action. The step that
ends a trial returns the next trial's initial observation, carrying that step's
reward and action as "previous".

All envs of the batch are in the same step of the episode (fixed-length
episodes), so which env is stepped is decided once for the whole batch.

>>> from obelisk.env import GridWorldEnv
>>> from obelisk.tasks import test_task
>>> real = GridWorldEnv([test_task()], replicas=2, seed=0)
>>> env = ThinkingEnv(real, GridWorldEnv([test_task()], replicas=2, seed=1), trial_steps=30)
>>> rollout = env.rollout(120)
>>> rollout.shape, rollout["next", "trial_return"].shape
(torch.Size([2, 120]), torch.Size([2, 120, 4]))
"""

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Binary, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from obelisk.schema import ThinkingConfig
from obelisk.env import INIT_STATE, GridWorldEnv
from obelisk.env import cells as C
from obelisk.env import observation
from obelisk.imagination import imagination_for, simulator_like


class ThinkingEnv(EnvBase):
    """Wraps a real ``GridWorldEnv`` and an imagination (any EnvBase with the same specs).

    Args:
        real: the environment of the real trial.
        imagination: where the agent thinks; None (or ``n_thinking_trials=0``) for no thinking.
        shadow: a simulator copy replaying the imagined actions for ground truth; built
            automatically when the imagination is not a simulator with the real rewards.
        blank_imagination: show all-zero observations while thinking (a control).
        hide_imagined_rewards: show every reward paid inside the imagination as 0 (with
            ``blank_imagination``: the blind control).
        reveal_real_trial: the agent input tells the imagined trials from the real one (the
            last-trial flag and the time of episode); False shows every imagined trial as the real
            trial's same step, so only memory tells them apart.

    Two hooks let a subclass change what is imagined (``obelisk.research.probes``):
    ``imagined_start`` (the world each imagined trial starts from) and ``shown_while_thinking``
    (the observation the agent is shown).
    """

    batch_locked = True

    def __init__(
        self,
        real: GridWorldEnv,
        imagination: EnvBase | None = None,
        n_thinking_trials: int = 3,
        trial_steps: int = 30,
        shadow: GridWorldEnv | None | bool = True,
        blank_imagination: bool = False,
        hide_imagined_rewards: bool = False,
        reveal_real_trial: bool = True,
    ):
        super().__init__(device=real.device, batch_size=real.batch_size)
        self.real, self.imagination = real, imagination
        self.n_thinking = n_thinking_trials if imagination is not None else 0
        self.n_trials = self.n_thinking + 1
        self.trial_steps, self.total_steps = trial_steps, self.n_trials * trial_steps
        self.blank_imagination, self.reveal_real_trial = blank_imagination, reveal_real_trial
        self.hide_imagined_rewards = hide_imagined_rewards
        if self.n_thinking and imagination.batch_size != real.batch_size:
            raise ValueError(
                f"imagination batch {tuple(imagination.batch_size)} != real batch {tuple(real.batch_size)}"
            )
        if shadow is True:
            shadow = None if self._imagination_is_true() else simulator_like(real, seed=7)
            if shadow is not None and isinstance(imagination, GridWorldEnv):
                shadow.rng.set_state(imagination.rng.get_state())  # replays its very mob moves
        self.shadow = shadow or None
        self._t = 0
        self.recorder = None  # the viewer's: ``start(env)`` at reset, ``step(...)`` after each step
        self._make_specs()

    def _imagination_is_true(self) -> bool:
        imag = self.imagination
        return imag is None or (isinstance(imag, GridWorldEnv) and imag.rewards == self.real.rewards)

    def _make_specs(self):
        batch, n = self.batch_size[0], self.n_trials
        spec = self.real.observation_spec.clone()
        spec["trial_return"] = Unbounded(shape=(batch, n), device=self.device)
        spec["trial_door_open"] = Binary(n=n, shape=(batch, n), dtype=torch.bool, device=self.device)
        spec["perceived_reward"] = Unbounded(shape=(batch, 1), device=self.device)
        spec["true_reward"] = Unbounded(shape=(batch, 1), device=self.device)
        self.observation_spec = spec
        self.action_spec = self.real.action_spec.clone()
        self.reward_spec = self.real.reward_spec.clone()
        done = Categorical(2, shape=(batch, 1), dtype=torch.bool, device=self.device)
        self.done_spec = Composite(
            done=done, terminated=done.clone(), truncated=done.clone(), shape=self.batch_size, device=self.device
        )

    def _set_seed(self, seed: int | None):
        seed = 0 if seed is None else int(seed)
        # The shadow shares the imagination's seed: when the imagination is a simulator
        # (with other rewards) both draw the same mob moves, so the shadow replays its trajectory.
        for offset, env in ((0, self.real), (1, self.imagination), (1, self.shadow)):
            if env is not None:
                env.set_seed(seed + 1000 * offset)

    # -- episode structure ---------------------------------------------------
    def trial(self) -> int:
        """The trial the next action belongs to (the last one is real)."""
        return min(self._t // self.trial_steps, self.n_trials - 1)

    def thinking(self) -> bool:
        return self.trial() < self.n_thinking

    def shown_step(self) -> int:
        """The step of the episode the agent is told it is at (``reveal_real_trial``)."""
        if self.reveal_real_trial or not self.thinking():
            return self._t
        return self.n_thinking * self.trial_steps + self._t % self.trial_steps

    def imagined_start(self) -> TensorDictBase:
        """The world each imagined trial starts from: the real env's initial state."""
        return self._init_state

    def shown_while_thinking(self, obs: torch.Tensor) -> torch.Tensor:
        """The agent's input while thinking, from the imagination's ``obs`` (changed in place)."""
        if self.blank_imagination:
            obs[:, : C.BINARY_SIZE] = 0.0
        return obs

    def _start_imagined_trial(self) -> TensorDictBase:
        init = TensorDict({INIT_STATE: self.imagined_start()}, batch_size=self.batch_size)
        if self.shadow is not None:
            self.shadow.reset(init.clone())
        return self.imagination.reset(init)

    def _reset(self, tensordict: TensorDictBase | None = None, **kwargs) -> TensorDictBase:
        if tensordict is not None and "_reset" in tensordict.keys() and not tensordict["_reset"].all():
            raise ValueError("ThinkingEnv steps its batch in lockstep: reset all envs at once")
        self._t = 0
        self._real_start = self.real.reset()
        self._init_state = self.real.initial_state()
        self._returns = torch.zeros(*self.batch_size, self.n_trials, device=self.device)
        self._door_open = torch.zeros(*self.batch_size, self.n_trials, dtype=torch.bool, device=self.device)
        start = self._start_imagined_trial() if self.n_thinking else self._real_start
        if self.recorder is not None:
            self.recorder.start(self)
        zeros = torch.zeros(*self.batch_size, 1, device=self.device)
        return self._output(start, zeros, zeros, None, was_real=None)

    def _step(self, tensordict: TensorDictBase) -> TensorDictBase:
        trial, thinking = self.trial(), self.thinking()
        # The inner envs' own ``_step``, as TransformedEnv calls its base env's: their outputs are
        # complete (their specs are checked in the tests), and ``EnvBase.step``'s checks cost every step.
        nxt = (self.imagination if thinking else self.real)._step(tensordict.select("action"))
        # A planned imagination (obelisk.research.planned) takes its own action: the agent is shown that one.
        action = nxt.get("action_taken", tensordict["action"])
        perceived = nxt["reward"]
        truth = self.shadow if (thinking and self.shadow is not None) else (self.imagination if thinking else self.real)
        true_reward = (
            self.shadow._step(TensorDict(action=action, batch_size=self.batch_size))["reward"]
            if truth is self.shadow
            else perceived
        )
        self._returns[:, trial] += true_reward.view(-1)
        self._door_open[:, trial] = self._door_state(truth)
        if self.recorder is not None:  # the viewer: what was seen and what was true, before any reset
            self.recorder.step(trial, nxt["binary_obs"], truth.world, perceived, true_reward)
        self._t += 1
        if self._t < self.total_steps and self._t % self.trial_steps == 0:
            nxt = self._start_imagined_trial() if self.thinking() else self._real_start
        return self._output(nxt, perceived, true_reward, action, was_real=not thinking)

    def advance(self, action: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor, bool]:
        """``_step`` on plain tensors, for imaginations and shadows that are ``GridWorldEnv``s
        (``obelisk.fast_episode``): step by the ``[B]`` int64 action indices, keep the trial
        summaries, start the next trial when due. Returns the ``[B]`` perceived and true rewards
        and whether the step was real; the agent's next view is that of ``shown_env()``."""
        trial, thinking = self.trial(), self.thinking()
        source = self.imagination if thinking else self.real
        perceived = source.advance(action)
        truth = self.shadow if (thinking and self.shadow is not None) else source
        true_reward = truth.advance(action) if truth is not source else perceived
        self._returns[:, trial] += true_reward
        self._door_open[:, trial] = self._door_state(truth)
        if self.recorder is not None:
            self.recorder.step(
                trial,
                observation.binary_observation(source.world),
                truth.world,
                perceived.view(-1, 1),
                true_reward.view(-1, 1),
            )
        self._t += 1
        if self._t < self.total_steps and self._t % self.trial_steps == 0 and self.thinking():
            self._start_imagined_trial()
        return perceived, true_reward, not thinking

    def shown_env(self) -> EnvBase:
        """The env whose world the agent sees next (and acts in): the imagination while thinking."""
        return self.imagination if self.thinking() else self.real

    def _door_state(self, env) -> torch.Tensor:
        if hasattr(env, "angel_door_open"):
            return env.angel_door_open()
        return torch.zeros(self.batch_size, dtype=torch.bool, device=self.device)

    def _output(self, source, perceived, true_reward, action, was_real: bool | None):
        """The agent's view of ``source`` after a step (``was_real``: in the real trial; None at reset)."""
        obs = source["observation"].clone()
        if self.thinking():
            obs = self.shown_while_thinking(obs)
        hidden = self.hide_imagined_rewards and was_real is False
        obs[:, C.PREV_REWARD] = 0.0 if hidden else perceived.view(-1)
        obs[:, C.PREV_ACTION] = 0.0 if action is None else action.float()
        obs[:, C.TIME_FRACTION] = self.shown_step() / self.total_steps
        obs[:, C.LAST_TRIAL] = float(self.shown_step() >= self.n_thinking * self.trial_steps)
        obs[:, C.END_OF_TRIAL] = float(self._t % self.trial_steps == self.trial_steps - 1)
        done = torch.full((*self.batch_size, 1), self._t >= self.total_steps, device=self.device)
        out = {
            "observation": obs,
            "binary_obs": obs[:, : C.BINARY_SIZE],
            "trial_return": self._returns.clone(),
            "trial_door_open": self._door_open.clone(),
            "perceived_reward": perceived,
            "true_reward": true_reward,
            "done": done,
            "terminated": done.clone(),
            "truncated": torch.zeros_like(done),
        }
        if was_real is not None:
            out["reward"] = perceived if was_real else torch.zeros_like(perceived)
        return TensorDict(out, batch_size=self.batch_size, device=self.device)


def make_thinking_env(real: GridWorldEnv, thinking: ThinkingConfig, seed: int, worldmodel=None) -> ThinkingEnv:
    """A ThinkingEnv over ``real`` that thinks as ``thinking`` says (no thinking for ``mode=none``).

    The core imaginations only; ``obelisk.episode.thinking_env`` adds the research probes.

    >>> from obelisk.tasks import test_task
    >>> env = make_thinking_env(GridWorldEnv([test_task()]), ThinkingConfig(mode="simulator"), seed=0)
    >>> env.n_trials, env.total_steps
    (4, 120)
    """
    if not thinking.thinks:
        return ThinkingEnv(real, None, 0, thinking.trial_steps)
    return ThinkingEnv(
        real,
        imagination_for(real, thinking, seed, worldmodel),
        thinking.n_thinking_trials,
        thinking.trial_steps,
        blank_imagination=thinking.blank,
        hide_imagined_rewards=thinking.hide_imagined_rewards,
        reveal_real_trial=thinking.reveal_real_trial,
    )

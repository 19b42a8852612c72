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

from collections.abc import Sequence

import torch
from tensordict import TensorDict, TensorDictBase
from torchrl.data import Binary, Categorical, Composite, Unbounded
from torchrl.envs import EnvBase

from obelisk.env import INIT_STATE, GridWorldEnv
from obelisk.env import cells as C


def simulator_like(env: GridWorldEnv, seed: int, rewards=None, plan: str | None = None) -> GridWorldEnv:
    """A simulator with ``env``'s tasks, batch and rules (rewards optionally overridden).

    Used as an imagination (reset from the real env's initial state) or as a shadow. With
    ``plan``, its actions follow that scripted plan (``obelisk.planned``), not the agent's.
    """
    kwargs = dict(replicas=env.replicas, seed=seed, device=env.device,
                  rewards=rewards if rewards is not None else env.rewards,
                  dynamics=env.dynamics, max_steps=env.max_steps, withheld=env.withheld)
    if plan is not None:
        from obelisk.planned import PlannedSimulator

        return PlannedSimulator(env.tasks, plan, **kwargs)
    return GridWorldEnv(env.tasks, **kwargs)


class ThinkingEnv(EnvBase):
    """Wraps a real ``GridWorldEnv`` and an imagination (any EnvBase with the same specs).

    Args:
        real: the environment of the real trial.
        imagination: where the agent thinks; None (or ``n_thinking_trials=0``) for no thinking.
        shadow: a simulator copy replaying the imagined actions for ground truth; built
            automatically when the imagination is not a simulator with the real rewards.
        blank_imagination: show all-zero observations while thinking (a baseline).
        decoy_shift: imagine env ``(i + decoy_shift) % B``'s task instead of env ``i``'s (a
            baseline: realistic imagined trials that say nothing about the real one). 0: off.
        hidden_codes: cell codes whose planes of the observation are zeroed while thinking
            (what in the imagined trials moves the real one?); ``blank_imagination`` zeroes all.
    """

    batch_locked = True

    def __init__(self, real: GridWorldEnv, imagination: EnvBase | None = None,
                 n_thinking_trials: int = 3, trial_steps: int = 30,
                 shadow: GridWorldEnv | None | bool = True, blank_imagination: bool = False,
                 decoy_shift: int = 0, hidden_codes: Sequence[int] = ()):
        super().__init__(device=real.device, batch_size=real.batch_size)
        self.real, self.imagination = real, imagination
        self.n_thinking = n_thinking_trials if imagination is not None else 0
        self.n_trials = self.n_thinking + 1
        self.trial_steps, self.total_steps = trial_steps, self.n_trials * trial_steps
        self.blank_imagination, self.decoy_shift = blank_imagination, int(decoy_shift)
        self.hidden_planes = [slice((code - 1) * C.N_CELLS, code * C.N_CELLS) for code in hidden_codes]
        if self.n_thinking and imagination.batch_size != real.batch_size:
            raise ValueError(f"imagination batch {tuple(imagination.batch_size)} != real batch "
                             f"{tuple(real.batch_size)}")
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
        self.done_spec = Composite(done=done, terminated=done.clone(), truncated=done.clone(),
                                   shape=self.batch_size, device=self.device)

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

    def _start_imagined_trial(self) -> TensorDictBase:
        start = self._init_state
        if self.decoy_shift:  # env i imagines env i + shift's task
            start = start.apply(lambda x: x.roll(-self.decoy_shift, dims=0))
        init = TensorDict({INIT_STATE: start}, batch_size=self.batch_size)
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
        self._door_open = torch.zeros(*self.batch_size, self.n_trials, dtype=torch.bool,
                                      device=self.device)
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
        # A planned imagination (obelisk.planned) takes its own action: the agent is shown that one.
        action = nxt.get("action_taken", tensordict["action"])
        perceived = nxt["reward"]
        truth = self.shadow if (thinking and self.shadow is not None) else (
            self.imagination if thinking else self.real)
        true_reward = (self.shadow._step(TensorDict(action=action, batch_size=self.batch_size))["reward"]
                       if truth is self.shadow else perceived)
        self._returns[:, trial] += true_reward.view(-1)
        self._door_open[:, trial] = self._door_state(truth)
        if self.recorder is not None:  # the viewer: what was seen and what was true, before any reset
            self.recorder.step(trial, nxt["binary_obs"], truth.world, perceived, true_reward)
        self._t += 1
        if self._t < self.total_steps and self._t % self.trial_steps == 0:
            nxt = self._start_imagined_trial() if self.thinking() else self._real_start
        return self._output(nxt, perceived, true_reward, action, was_real=not thinking)

    def _door_state(self, env) -> torch.Tensor:
        if hasattr(env, "angel_door_open"):
            return env.angel_door_open()
        return torch.zeros(self.batch_size, dtype=torch.bool, device=self.device)

    def _output(self, source, perceived, true_reward, action, was_real: bool | None):
        """The agent's view of ``source`` after a step (``was_real``: in the real trial; None at reset)."""
        obs = source["observation"].clone()
        if self.thinking() and self.blank_imagination:
            obs[:, :C.BINARY_SIZE] = 0.0
        for plane in self.hidden_planes if self.thinking() else ():
            obs[:, plane] = 0.0
        obs[:, C.PREV_REWARD] = perceived.view(-1)
        obs[:, C.PREV_ACTION] = 0.0 if action is None else action.float()
        obs[:, C.TIME_FRACTION] = self._t / self.total_steps
        obs[:, C.LAST_TRIAL] = float(not self.thinking())
        obs[:, C.END_OF_TRIAL] = float(self._t % self.trial_steps == self.trial_steps - 1)
        done = torch.full((*self.batch_size, 1), self._t >= self.total_steps, device=self.device)
        out = {"observation": obs, "binary_obs": obs[:, :C.BINARY_SIZE],
               "trial_return": self._returns.clone(), "trial_door_open": self._door_open.clone(),
               "perceived_reward": perceived, "true_reward": true_reward,
               "done": done, "terminated": done.clone(), "truncated": torch.zeros_like(done)}
        if was_real is not None:
            out["reward"] = perceived if was_real else torch.zeros_like(perceived)
        return TensorDict(out, batch_size=self.batch_size, device=self.device)


IMAGINATIONS = ("simulator", "worldmodel", "encoded", "none")


def worldmodel_options(thinking_cfg) -> dict:
    """``WorldModelEnv``'s options from a thinking config: P's temperature, the binarisation."""
    return {"latent_temperature": thinking_cfg.get("latent_temperature", 1.0),
            "binarise": thinking_cfg.get("binarise", "moves")}


def make_thinking_env(real: GridWorldEnv, mode: str, seed: int, n_thinking_trials: int = 3,
                      trial_steps: int = 30, rewards: dict | None = None,
                      blank: bool = False, worldmodel=None, decoy_shift: int = 0,
                      plan: str | None = None, hide: Sequence[str] = (),
                      worldmodel_options: dict | None = None) -> ThinkingEnv:
    """A ThinkingEnv over ``real`` whose imagination is named by ``mode`` (see ``IMAGINATIONS``).

    ``rewards`` overrides rewards inside a simulator imagination only (the causal
    experiment); ``worldmodel`` is what ``obelisk.worldmodel.load_worldmodel`` returns;
    ``plan`` makes the imagined trials follow a scripted plan (``obelisk.planned.PLANS``);
    ``hide`` names cells (``obelisk.env.cells.NAMES``) shown as empty while thinking;
    ``worldmodel_options`` go to ``WorldModelEnv`` (``latent_temperature``, ``binarise``;
    ``worldmodel_options(thinking_cfg)`` reads them from a thinking config).
    """
    unknown = [name for name in hide if name not in C.CODE_OF]
    if unknown:
        raise ValueError(f"thinking.hide holds {', '.join(map(repr, unknown))}, not a cell; "
                         f"choose from {', '.join(sorted(C.CODE_OF))}")
    rewards = {k: v for k, v in (rewards or {}).items() if v is not None}  # None: as in env
    if mode not in IMAGINATIONS:
        raise ValueError(f"thinking mode {mode!r} is unknown; choose one of {', '.join(IMAGINATIONS)}")
    if mode == "none" or n_thinking_trials == 0:
        return ThinkingEnv(real, None, 0, trial_steps)
    if mode in ("worldmodel", "encoded") and worldmodel is None:
        raise ValueError(f"thinking={mode} needs a trained world model (worldmodel.checkpoint)")
    if rewards and mode != "simulator":
        raise ValueError("thinking.rewards overrides need thinking=simulator")
    if plan is not None and mode != "simulator":
        raise ValueError(f"thinking.plan={plan} needs thinking=simulator, not {mode}")
    if mode == "simulator":
        merged = dict(real.settings()["rewards"], **(rewards or {}))
        imagination = simulator_like(real, seed=seed + 1, rewards=merged, plan=plan)
    elif mode == "worldmodel":
        from obelisk.worldmodel import WorldModelEnv
        imagination = WorldModelEnv(worldmodel, real, seed=seed + 1, **(worldmodel_options or {}))
    else:
        from obelisk.worldmodel import EncodedEnv
        binarisation = (worldmodel_options or {}).get("binarise", "threshold")
        imagination = EncodedEnv(simulator_like(real, seed=seed + 1), worldmodel, binarise=binarisation)
    return ThinkingEnv(real, imagination, n_thinking_trials, trial_steps, blank_imagination=blank,
                       decoy_shift=decoy_shift, hidden_codes=[C.CODE_OF[name] for name in hide])

"""Training the thinking agent: A2C over whole episodes, on an evolving task pool.

Every episode re-seeds torch and the envs from ``(seed, episode)``, so a run
resumed from a checkpoint (agent, optimiser, task pool, episode counter) replays
exactly what an uninterrupted run would have done, on CPU.
"""

import dataclasses
import json
import os

import torch
from hydra.utils import instantiate
from omegaconf import OmegaConf

from obelisk.checkpoint import CheckpointError, load_checkpoint, save_checkpoint
from obelisk.device import resolve_device
from obelisk.env import GridWorldEnv
from obelisk.episode import play, thinking_env
from obelisk.schema import ProbesConfig, ThinkingConfig
from obelisk.tasks import test_task
from obelisk.train.logging import postfix, trim_scalar_logs
from obelisk.train.resume import agent_optim_state, settings
from obelisk.train.keep import CheckpointRule
from obelisk.train.loss import loss_reward, make_loss, reduce_losses, write_advantage
from obelisk.train.metrics import evaluation_metrics


class AgentTrainer:
    """Holds the agent, its optimiser and the task pool; ``run`` trains to ``train.episodes``."""

    def __init__(self, cfg, checkpoint_path: str):
        self.cfg, self.checkpoint_path = cfg, checkpoint_path
        self.device = resolve_device(cfg.device)
        self.env_cfg = {"rewards": dict(cfg.env.rewards), "dynamics": dict(cfg.env.dynamics)}
        self.thinking: ThinkingConfig = OmegaConf.to_object(cfg.thinking)
        self.pool = instantiate(cfg.curriculum, seed=cfg.seed)
        probe = GridWorldEnv([test_task()])
        torch.manual_seed(int(cfg.seed))  # the initial weights
        build_agent = instantiate(cfg.agent.net, _partial_=True)  # sizes come from the specs
        self.agent = build_agent(observation_spec=probe.observation_spec, action_spec=probe.action_spec).to(self.device)
        self.loss = make_loss(self.agent, cfg.agent.loss)
        self.optim = instantiate(cfg.agent.optim)(self.agent.parameters())
        if cfg.train.get("init_agent"):  # weights only: a fresh optimiser, pool and episode count
            self._init_weights(cfg.train.init_agent, probe)
        self.episode = 0
        self.last_eval, self.last_eval_episode = {}, None
        self.keep = CheckpointRule(cfg.train.keep, cfg.benchmark.families, os.path.dirname(checkpoint_path))
        self._env, self._env_tasks = None, None

    def _init_weights(self, path: str, probe) -> None:
        from obelisk.agent.checkpoint import agent_signature, load_agent

        loaded, _ = load_agent(path, probe.observation_spec, probe.action_spec)
        if agent_signature(loaded) != agent_signature(self.agent):
            raise CheckpointError(
                f"train.init_agent={path} holds an agent of {agent_signature(loaded)}, "
                f"the config builds {agent_signature(self.agent)}"
            )
        self.agent.load_state_dict(loaded.state_dict())

    # -- envs ----------------------------------------------------------------
    def _episode_seed(self, episode: int, stream: int = 0) -> int:
        return (int(self.cfg.seed) * 1_000_003 + episode) * 4 + stream

    def _thinking_mode(self, episode: int) -> str:
        """The imagination of training episode ``episode``: the warm-up may think otherwise."""
        warmup = self.pool.warmup_thinking
        return warmup if self.pool.in_warmup(episode) and warmup else self.thinking.train_mode

    def _training_thinking(self, mode: str, blank: bool = False) -> ThinkingConfig:
        """Training thinks plainly: the real rewards, no probes; ``blank`` for the blank baseline."""
        return dataclasses.replace(
            self.thinking,
            mode=mode,
            blank=blank,
            probes=ProbesConfig(),
            rewards={k: None for k in self.thinking.rewards},
        )

    def _thinking_env(self, tasks, seed: int, blank: bool = False, mode: str | None = None):
        real = GridWorldEnv(
            tasks,
            self.pool.replicas,
            seed=seed,
            device=self.device,
            withheld=self.pool.guarded,
            max_steps=self.thinking.trial_steps,
            random_flip=self.pool.random_flip,
            **self.env_cfg,
        )
        thinking = self._training_thinking(mode or self._thinking_mode(self.episode), blank)
        return self.agent.wrap_env(thinking_env(real, thinking, seed))

    def _play(self, tasks, seed: int, reuse: bool, grad: bool = False, blank: bool = False):
        mode = self._thinking_mode(self.episode)
        if not reuse or self._env_tasks != (tasks, mode):
            env = self._thinking_env(tasks, seed, blank, mode)
            if reuse:
                self._env, self._env_tasks = env, (list(tasks), mode)
        env = self._env if reuse else env
        env.set_seed(seed)
        torch.manual_seed(seed)
        return play(env, self.agent, env.base_env.total_steps, grad=grad, fast=self.cfg.train.get("fast_rollout", True))

    # -- one episode, one generation event -------------------------------------
    def train_episode(self) -> dict:
        keep_graph = self.cfg.agent.loss.gradient == "rollout"
        if not self.pool.in_warmup(self.episode):
            self.pool.refresh()
        rollout = self._play(
            self.pool.tasks_for(self.episode), self._episode_seed(self.episode), reuse=True, grad=keep_graph
        )
        trial_return = rollout["next", "trial_return"][:, -1]
        if not bool(torch.isfinite(trial_return).all()):
            raise self._stopped("non-finite trial returns in the rollout")
        warmup = self.pool.in_warmup(self.episode)  # the warm-up's tasks are not the pool's
        if self.pool.baseline == "first_trial" and not warmup:  # blank: scored at generation events
            self.pool.observe(trial_return.cpu())
        rollout["next", "reward"] = self._loss_reward(rollout)
        if keep_graph:
            self.agent.next_embed(rollout)  # the rollout's own embeddings, graph included
        else:
            self.agent.embed_episodes(rollout)  # one fused LSTM pass: the same gradient
        self._write_advantage(rollout)
        losses = reduce_losses(
            self.loss(rollout),
            rollout.shape[-1] - self.thinking.trial_steps,
            self.cfg.agent.loss.get("imagined_entropy_scale", 1.0),
        )
        total = sum(value for key, value in losses.items() if key.startswith("loss_"))
        if not torch.isfinite(total):
            raise self._stopped(f"non-finite loss ({float(total.detach())})")
        self.optim.zero_grad()
        total.backward()
        grad_norm = torch.nn.utils.clip_grad_norm_(self.agent.parameters(), self.cfg.agent.loss.max_grad_norm)
        if not torch.isfinite(grad_norm):  # clipping a nan gradient leaves nan: never step on it
            raise self._stopped(f"non-finite gradient norm ({float(grad_norm)})")
        self.optim.step()
        means = trial_return.mean(0).tolist()
        prefix = "train/warmup_" if warmup else "train/"
        metrics = {f"{prefix}trial{k + 1}_reward": v for k, v in enumerate(means)}
        metrics.update(
            {f"train/{k}": float(v.detach()) for k, v in losses.items()}, **{"train/grad_norm": float(grad_norm)}
        )
        return metrics

    def _stopped(self, what: str) -> FloatingPointError:
        return FloatingPointError(
            f"{what} at episode {self.episode}; stopped, the last good checkpoint {self.checkpoint_path} is kept"
        )

    def _loss_reward(self, rollout) -> torch.Tensor:
        return loss_reward(rollout, self.cfg.agent.loss.get("imagined_reward_coeff", 0.0))

    def _write_advantage(self, rollout) -> None:
        per_task = self.cfg.agent.loss.get("per_task_advantage", False)
        write_advantage(rollout, self.loss.value_estimator, self.pool.replicas if per_task else None)

    def _score_tasks(self, tasks, stream: int) -> torch.Tensor:
        """Scores of ``tasks`` from one episode without gradient (two with the blank baseline)."""
        seed = self._episode_seed(self.episode, stream)
        returns = self._play(tasks, seed, reuse=False)["next", "trial_return"][:, -1].cpu()
        reference = None
        if self.pool.baseline == "blank":  # same seed: the same real-env random stream
            blank = self._play(tasks, seed, reuse=False, blank=True)
            reference = blank["next", "trial_return"][:, -1, -1].cpu()
        return self.pool.score(returns, self.pool.replicas, reference)

    def generation_event(self) -> dict:
        candidates = self.pool.generate()  # drawn even when nothing evolves: the pool's stream stays the same
        if not self.pool.evolving:  # every slot kept or fresh: scoring the candidates would change nothing
            return {"curriculum/replaced": 0}
        scores = self._score_tasks(candidates, stream=1)
        current = self._score_tasks(self.pool.tasks, stream=3) if self.pool.baseline == "blank" else None
        slots = self.pool.replace(current, candidates, scores, episode=self.episode)
        return {
            "curriculum/replaced": len(slots),
            "curriculum/best_candidate": float(scores.max()),
            "curriculum/pool_mean_score": float(torch.nan_to_num(self.pool.scores).mean()),
        }

    def evaluate(self) -> dict:
        """The benchmark's validation figures (``obelisk.train.metrics``), under ``eval/``."""
        metrics = evaluation_metrics(
            self.agent,
            "eval",
            env_cfg=self.env_cfg,
            thinking=self._training_thinking(self.thinking.train_mode),
            n_envs=self.cfg.train.eval_envs,
            seed=self._episode_seed(self.episode, stream=2),
            device=self.device,
            fast=self.cfg.train.fast_rollout,
            families=list(self.cfg.benchmark.families),
            map_seed=int(self.cfg.benchmark.map_seed),
        )
        self.last_eval, self.last_eval_episode = metrics, self.episode
        metrics["eval/validation_score"] = self.keep.consider(self, metrics)
        return metrics

    # -- checkpoints -----------------------------------------------------------
    def signature(self) -> dict:
        return {
            "hidden_size": self.agent.hidden_size,
            "egocentric_radius": self.agent.egocentric_radius,
            "n_tasks": self.pool.n_tasks,
            "replicas": self.pool.replicas,
        }

    def save(self) -> None:
        payload = {
            "episode": self.episode,
            "agent": self.agent.state_dict(),
            "optim": self.optim.state_dict(),
            "pool": self.pool.state_dict(),
            "keep": self.keep.state_dict(),
            "config": settings(self.cfg),
        }  # what a resume compares its settings with
        save_checkpoint(
            self.checkpoint_path, payload, kind="agent_training", signature=self.signature(), may_be_nan=("pool",)
        )  # unscored tasks have nan scores
        self._write_pool_history()

    def _write_pool_history(self) -> None:
        """The pool's replacement history and current tasks, readable beside the checkpoint."""
        path = os.path.join(os.path.dirname(self.checkpoint_path), "curriculum.json")
        with open(path + ".tmp", "w") as f:
            json.dump(
                {
                    "episode": self.episode,
                    "history": self.pool.history,
                    "tasks": {t.name: t.to_ascii() for t in self.pool.tasks},
                },
                f,
                indent=1,
            )
        os.replace(path + ".tmp", path)

    def load(self) -> None:
        """Resume from the checkpoint. A file written before the removed knobs (docs/findings.md,
        "Knobs removed from the schema") may hold their state too (``reward_head``, ``average``,
        ``mirror_teacher``, ``advantage_norm``): it is ignored, and so is the reward head's share
        of the optimiser state."""
        state = load_checkpoint(self.checkpoint_path, "agent_training", self.signature())
        self.agent.load_state_dict(state["agent"])
        self.optim.load_state_dict(agent_optim_state(state["optim"], len(list(self.agent.parameters()))))
        for group in self.optim.param_groups:  # the saved state holds the old lr: follow the settings
            group["lr"] = float(self.cfg.agent.optim.lr)
        self.pool.load_state_dict(state["pool"])
        self.keep.load_state_dict(state.get("keep"))
        self.episode = state["episode"]

    def export(self, path: str, manifest: dict) -> None:
        """Write the agent alone to ``path``, with its last evaluation in the manifest."""
        from obelisk.agent.checkpoint import save_agent

        manifest = {**manifest, **self.last_eval, "evaluated_at_episode": self.last_eval_episode}
        save_agent(path, self.agent, manifest)

    def step(self) -> dict:
        """One training episode, preceded by a generation event when due; metrics to log."""
        metrics = {}
        if self.pool.generation_due(self.episode):
            metrics.update(self.generation_event())
        metrics.update(self.train_episode())
        self.episode += 1
        return metrics


def train_agent(cfg, run_dir: str, logger, progress=None) -> AgentTrainer:
    """Train (or resume) to ``cfg.train.episodes``, logging and checkpointing as configured."""
    trainer = AgentTrainer(cfg, os.path.join(run_dir, "agent_training.pt"))
    if cfg.resume and os.path.exists(trainer.checkpoint_path):
        trainer.load()
        trim_scalar_logs(os.path.join(run_dir, "csv"), trainer.episode)  # logged again from here
        if progress is not None:  # start the bar at the resumed episode, so the rate and ETA
            progress.initial = progress.n = progress.last_print_n = trainer.episode  # count new ones
            progress.refresh()
    train = cfg.train
    while trainer.episode < train.episodes:
        metrics = trainer.step()
        done = trainer.episode
        if done % train.eval_every == 0 or done == train.episodes:
            metrics.update(trainer.evaluate())
        if done % train.log_every == 0 or "eval/trial1_reward" in metrics:
            logger.log(metrics, step=done)
        if done % train.checkpoint_every == 0 or done == train.episodes:
            logger.commit()  # first: the rows a checkpoint holds are on disk before it
            trainer.save()
        if train.get("snapshot_every") and done % train.snapshot_every == 0:
            trainer.export(os.path.join(run_dir, f"agent_{done}.pt"), {"episodes": done})
        if progress is not None:
            progress.update(1)
            progress.set_postfix(postfix({**trainer.last_eval, **metrics}), refresh=False)
    return trainer

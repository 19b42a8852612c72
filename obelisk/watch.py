"""Watch the agent think: imagined trials beside what really would have happened, and the real trial.

``python run.py stage=watch`` plays one env (the test task, or ``eval.task_file``),
prints ASCII frames (one per step: every trial at that step, side by side; for
imagined trials the imagination above the shadow replay's truth) and writes an
animated GIF with the same frames.
"""

import os

import torch
from torchrl.envs.utils import ExplorationType

from obelisk.env import GridWorldEnv
from obelisk.env import cells as C
from obelisk.tasks.task import SYMBOL_OF
from obelisk.episode import SUMMARY_KEYS, play_episode, thinking_env
from obelisk.schema import ThinkingConfig


def grid_from_binary(binary: torch.Tensor) -> torch.Tensor:
    """``[9, 9]`` cell codes from a (possibly imagined) 816-value observation; 0 where no plane is on."""
    planes = binary[: C.N_PLANES * C.N_CELLS].view(C.N_PLANES, C.SIZE, C.SIZE) > 0.5
    code = torch.arange(1, C.N_CODES).view(-1, 1, 1)
    # The lowest code wins where an imagined cell has several planes on.
    return torch.where(planes, code, C.N_CODES).amin(0).masked_fill_(~planes.any(0), 0)


def ascii_grid(grid: torch.Tensor) -> list[str]:
    return ["".join(SYMBOL_OF[int(v)] for v in row) for row in grid]


class TrialRecorder:
    """Collects, per trial, the seen and true grids of env 0 at every step (plus the start)."""

    def start(self, env):
        start = env.real.initial_state()["grid"][0].clone()
        self.seen = [[start] for _ in range(env.n_trials)]
        self.true = [[start] for _ in range(env.n_trials)]
        self.reward_seen = [0.0] * env.n_trials
        self.reward_true = [0.0] * env.n_trials

    def step(self, trial, seen_obs, true_world, perceived, true_reward):
        self.seen[trial].append(grid_from_binary(seen_obs[0]))
        self.true[trial].append(true_world.grid[0].clone())
        self.reward_seen[trial] += float(perceived[0])
        self.reward_true[trial] += float(true_reward[0])


def frames_as_text(rec: TrialRecorder, n_thinking: int) -> list[str]:
    """One text frame per step: trials side by side, imagination above truth for imagined trials."""
    frames = []
    for step in range(len(rec.seen[0])):
        blocks = []
        for k in range(len(rec.seen)):
            kind = "imagined" if k < n_thinking else "real"
            head = f"{k + 1}: {kind}".ljust(12)
            lines = [head[:12]] + [s + "   " for s in ascii_grid(rec.seen[k][step])]
            if k < n_thinking:
                lines += ["truth".ljust(12)] + [s + "   " for s in ascii_grid(rec.true[k][step])]
            blocks.append([line.ljust(12) for line in lines])
        height = max(len(b) for b in blocks)
        rows = [" ".join(b[i] if i < len(b) else " " * 12 for b in blocks) for i in range(height)]
        frames.append(f"step {step}\n" + "\n".join(rows))
    return frames


def watch(
    agent, env_cfg: dict, thinking: ThinkingConfig, task, seed: int, out_dir: str, worldmodel=None, show=True
) -> dict:
    """Play one episode of ``task``; print the frames, write ``watch.gif``; return paths and rewards."""
    from obelisk.plots import animate_trials

    real = GridWorldEnv([task], replicas=1, seed=seed, random_flip=task.name == "test", **env_cfg)
    env = thinking_env(real, thinking, seed, worldmodel)
    torch.manual_seed(seed)
    env.set_seed(seed)
    rec = env.recorder = TrialRecorder()
    play_episode(
        agent.wrap_env(env), agent.policy, env.total_steps, keep=SUMMARY_KEYS, exploration=ExplorationType.RANDOM
    )
    frames = frames_as_text(rec, env.n_thinking)
    if show:
        print("\n\n".join(frames))
    gif = animate_trials(rec, env.n_thinking, os.path.join(out_dir, "watch.gif"))
    return {"gif": gif, "frames": len(frames), "reward_seen": rec.reward_seen, "reward_true": rec.reward_true}

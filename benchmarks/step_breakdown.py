"""Where one training step's time goes: each layer of the rollout, from the bare rules up.

    python benchmarks/step_breakdown.py [--preset cpu] [--rounds 5] [--threads 2]

At the preset's training batch (``cpu``: 200), thinking in the simulator, each row is the
best of ``--rounds`` runs of 120 steps (a whole thinking episode), in milliseconds a step.
Each layer includes the ones above it: the rules alone; ``GridWorldEnv._step`` (the rules,
random draws, reward bookkeeping and the 837-value input); ``ThinkingEnv.step`` with
``step_mdp``; the training env (TorchRL's transforms for the LSTM); then the policy alone
(its LSTMModule alone, and the bare ``nn.LSTM`` step), and everything together as
``play_episode`` runs it, and the fast episode (``obelisk.fast_episode``, with the agent's
configured sparse input product) that training plays instead. The last two rows compare the LSTM's input product, dense,
with an ``embedding_bag`` over the input's nonzero entries (it is ~95% zeros). The last line
printed is one JSON object.
"""

import argparse
import json
import os
import tempfile
import time

import torch
from hydra import compose, initialize_config_dir
from torchrl.envs.utils import step_mdp

import obelisk.schema  # noqa: F401  (registers the config schema)
from obelisk.env import rules
from obelisk.train.agent import AgentTrainer
from obelisk.episode import LOSS_KEYS, play

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")
STEPS = 120


def per_step_ms(step, reset, rounds: int) -> float:
    """Best of ``rounds`` runs of ``STEPS`` calls ``td = step(td)`` from ``reset()``, ms a call."""
    best = float("inf")
    for _ in range(rounds):
        td = reset()
        start = time.perf_counter()
        for _ in range(STEPS):
            td = step(td)
        best = min(best, (time.perf_counter() - start) / STEPS * 1e3)
    return best


def layers(trainer, rounds: int) -> dict:
    env = trainer._thinking_env(trainer.pool.tasks_for(0), seed=1)  # the training env, with transforms
    thinking, real, policy = env.base_env, env.base_env.real, trainer.agent.policy
    action = real.action_spec.rand()
    index = torch.zeros(real.batch_size[0], dtype=torch.long)
    draws = rules.sample_draws(real.rng, real.batch_size[0])

    def rules_step(td):
        real._world = rules.step_counting_angel_kills(real._world, index, draws, real.rewards, real.dynamics)[0]
        return td

    def stepped(layer):
        def step(td):
            td["action"] = action
            return step_mdp(layer.step(td), keep_other=True, exclude_action=False)

        return step

    def acting(td):
        td = env.step(policy(td))
        td.select(*LOSS_KEYS)
        return step_mdp(td, keep_other=True, exclude_action=False)

    def alone(module):
        return lambda td: (module(td.clone()), td)[1]

    lstm = trainer.agent.lstm.lstm
    inputs = env.reset()["observation"].unsqueeze(1)
    state = tuple(torch.zeros(1, inputs.shape[0], lstm.hidden_size) for _ in range(2))
    with torch.no_grad():
        return {
            "rules": per_step_ms(rules_step, real.reset, rounds),
            "GridWorldEnv._step": per_step_ms(
                lambda td: (real._step(td.set("action", action)), td)[1], real.reset, rounds
            ),
            "ThinkingEnv.step + step_mdp": per_step_ms(stepped(thinking), thinking.reset, rounds),
            "training env (transforms) .step + step_mdp": per_step_ms(stepped(env), env.reset, rounds),
            "policy alone": per_step_ms(alone(policy), env.reset, rounds),
            "  its LSTMModule alone": per_step_ms(alone(trainer.agent.lstm), env.reset, rounds),
            "  the bare nn.LSTM step": per_step_ms(lambda td: (lstm(inputs, state), td)[1], env.reset, rounds),
            "policy + env + select + step_mdp (play_episode)": per_step_ms(acting, env.reset, rounds),
            "fast episode (obelisk.fast_episode), as configured": fast_ms(env, trainer.agent, rounds),
            **input_product(inputs[:, 0], lstm.weight_ih_l0.detach(), rounds),
        }


def fast_ms(env, agent, rounds: int) -> float:
    """Best of ``rounds`` whole fast episodes (``obelisk.episode.play``), ms a step."""
    best = float("inf")
    for _ in range(rounds):
        start = time.perf_counter()
        play(env, agent, STEPS)
        best = min(best, (time.perf_counter() - start) / STEPS * 1e3)
    return best


def input_product(inputs: torch.Tensor, weight: torch.Tensor, rounds: int) -> dict:
    """The LSTM's input product dense, and as an ``embedding_bag`` over the nonzero inputs."""
    rows = weight.t().contiguous()
    batch = torch.arange(inputs.shape[0])

    def bag(td):
        nonzero = inputs.nonzero()
        offsets = torch.searchsorted(nonzero[:, 0].contiguous(), batch)
        torch.nn.functional.embedding_bag(
            nonzero[:, 1], rows, offsets, mode="sum", per_sample_weights=inputs[nonzero[:, 0], nonzero[:, 1]]
        )
        return td

    return {
        "input product, dense": per_step_ms(lambda td: (inputs @ rows, td)[1], lambda: None, rounds),
        "input product, embedding_bag": per_step_ms(bag, lambda: None, rounds),
    }


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--preset", default="cpu")
    parser.add_argument("--rounds", type=int, default=5)
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    scratch = tempfile.mkdtemp(prefix="obelisk-bench-")  # a run directory nothing is kept in
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config", overrides=[f"preset={args.preset}", "thinking=simulator", "logger=none", f"run_dir={scratch}"]
        )
    trainer = AgentTrainer(cfg, os.path.join(scratch, "unused.pt"))
    batch = trainer.pool.n_tasks * trainer.pool.replicas
    rows = layers(trainer, args.rounds)
    print(
        f"batch {batch}, hidden {trainer.agent.hidden_size}, {args.threads} threads, "
        f"best of {args.rounds} runs of {STEPS} steps"
    )
    for name, ms in rows.items():
        print(f"{name:<50} {ms:7.3f} ms a step")
    print(
        json.dumps(
            {"batch": batch, "threads": args.threads, **{name.strip(): round(ms, 4) for name, ms in rows.items()}}
        )
    )


if __name__ == "__main__":
    main()

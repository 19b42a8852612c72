"""Training throughput: one A2C iteration against the bare network it trains, and against the plain path.

``iteration_s``: one training episode of ``AgentTrainer.train_episode`` (thinking rollout
of 120 steps with the policy, then the A2C loss, backward and an Adam step) as configured:
the fast episode (``train.fast_rollout``, ``obelisk/fast_episode.py``) and the sparse input
product (``agent.net.sparse_input``, ``obelisk/agent/sparse.py``). ``plain_iteration_s``: the
same with both off (TorchRL's step loop and nn.LSTM's dense product, the path before them);
``speedup_vs_plain`` is their ratio, and ``fast_dense_iteration_s`` the fast episode alone.
These variants, and both ways of getting the LSTM's graph (``agent.loss.gradient``), alternate
in one process. ``network_fwd_bwd_s``: the bare LSTM actor-critic with nn.LSTM's dense kernel,
forward and backward over the same batch and 120 steps of random input, in the same process;
``overhead`` is iteration / network. ``network_sparse_fwd_bwd_s``: the same network with the
sparse product over a recorded episode's (sparse) observations, the network as trained
(``overhead_vs_sparse_network``). The breakdown says where the rest goes, and what the LSTM
kernel of the dense pass changes (PyTorch's own against oneDNN's, PyTorch's CPU default).
``policy_alone_s``: the plain policy's 120 sequential steps on a recorded episode, without the env.
Like ``run.py``, it first calls ``obelisk.memory.keep_freed_blocks()``. ``--egocentric-radius r``
times an agent whose grid is re-centred on it (``agent.net.egocentric_radius``; 0, the default: the
paper's flat input).

    python benchmarks/train_throughput.py [--preset cpu] [--iterations 3] [--threads 2] [--egocentric-radius 0]
"""

import argparse
import json
import os
import statistics
import tempfile
import time

import torch
from hydra import compose, initialize_config_dir

import obelisk.schema  # noqa: F401  (registers the config schema)
from obelisk.train.agent import AgentTrainer
from obelisk.episode import play, play_episode
from obelisk.memory import keep_freed_blocks

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")


def timed(fn, iterations: int) -> float:
    fn()  # warm-up
    start = time.perf_counter()
    for _ in range(iterations):
        fn()
    return (time.perf_counter() - start) / iterations


VARIANTS = {  # name: (agent.loss.gradient or None for the configured one, fast_rollout, sparse_input)
    "configured": (None, True, True),
    "plain": (None, False, False),
    "fast_dense": (None, True, False),
    "rollout": ("rollout", True, True),
    "recompute": ("recompute", True, True),
}


def interleaved(trainer, iterations: int) -> dict:
    """Median seconds of ``train_episode`` per variant of ``VARIANTS``, the variants alternating.

    Alternating (not one block each) keeps the machine's drift out of their ratios:
    timings here vary by 20-40% over a minute.
    """
    cfg, agent = trainer.cfg, trainer.agent
    configured = (cfg.agent.loss.gradient, cfg.train.fast_rollout, agent.sparse_input)
    times = {name: [] for name in VARIANTS}
    for i in range(iterations + 1):
        for name, (gradient, fast, sparse) in VARIANTS.items():
            cfg.agent.loss.gradient, cfg.train.fast_rollout = gradient or configured[0], fast
            agent.sparse_input = sparse
            start = time.perf_counter()
            trainer.train_episode()
            if i > 0:  # the first round warms up
                times[name].append(time.perf_counter() - start)
    cfg.agent.loss.gradient, cfg.train.fast_rollout, agent.sparse_input = configured
    return {name: statistics.median(t) for name, t in times.items()}


def bare_network(trainer, batch: int, steps: int, observation: torch.Tensor | None = None):
    """Forward and backward of the LSTM actor-critic over ``observation`` (default: random, dense)."""
    agent = trainer.agent
    obs = torch.rand(batch, steps, agent.obs_size) if observation is None else observation
    params = list(agent.parameters())

    def run():
        from tensordict import TensorDict

        td = TensorDict(
            {"observation": obs, "is_init": torch.zeros(batch, steps, 1, dtype=torch.bool)}, batch_size=[batch, steps]
        )
        td["is_init"][:, 0] = True
        trainer.agent.embed_episodes(td)
        logits = agent.actor.module[0](td)["logits"]
        value = agent.critic(td)["state_value"]
        (logits.logsumexp(-1).mean() + value.mean()).backward()
        for p in params:
            p.grad = None

    return run


def with_sparse(agent, sparse: bool, run):
    def wrapped():
        configured, agent.sparse_input = agent.sparse_input, sparse
        try:
            return run()
        finally:
            agent.sparse_input = configured

    return wrapped


def kernels(trainer, run, iterations: int) -> dict:
    """Median seconds of ``run`` with each LSTM kernel of the pass over whole episodes, alternating:
    PyTorch's own (the agent's choice, ``LSTMActorCritic.native_sequence_kernel``) and oneDNN's
    (PyTorch's CPU default)."""
    times = {True: [], False: []}
    for i in range(iterations + 1):
        for native in times:
            trainer.agent.native_sequence_kernel = native
            start = time.perf_counter()
            run()
            if i > 0:
                times[native].append(time.perf_counter() - start)
    trainer.agent.native_sequence_kernel = True
    return {"native": statistics.median(times[True]), "onednn": statistics.median(times[False])}


def policy_alone(trainer, env, steps: int):
    """The policy's 120 sequential steps on a recorded episode's inputs, without the env."""
    recorded = play_episode(
        env, trainer.agent.policy, steps, keep=("observation", "is_init", "recurrent_state_h", "recurrent_state_c")
    )

    def run():
        with torch.no_grad():
            for t in range(steps):
                trainer.agent.policy(recorded[:, t].clone())

    return run


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--preset", default="cpu")
    parser.add_argument("--iterations", type=int, default=3)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("--egocentric-radius", type=int, default=0)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    keep_freed_blocks()  # as run.py: every variant and the bare network reuse freed pages
    scratch = tempfile.mkdtemp(prefix="obelisk-bench-")  # a run directory nothing is kept in
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config",
            overrides=[
                f"preset={args.preset}",
                "thinking=simulator",
                "logger=none",
                f"run_dir={scratch}",
                f"agent.net.egocentric_radius={args.egocentric_radius}",
            ],
        )
    trainer = AgentTrainer(cfg, os.path.join(scratch, "unused.pt"))
    agent, batch = trainer.agent, trainer.pool.n_tasks * trainer.pool.replicas
    steps = cfg.thinking.trial_steps * (cfg.thinking.n_thinking_trials + 1)
    iterations = interleaved(trainer, args.iterations)
    iteration, configured = iterations["configured"], cfg.agent.loss.gradient
    dense = lambda run: with_sparse(agent, False, run)  # noqa: E731
    iteration_kernels = kernels(trainer, dense(trainer.train_episode), args.iterations)
    network_kernels = kernels(trainer, dense(bare_network(trainer, batch, steps)), args.iterations)
    network = network_kernels["native"]
    env = trainer._env
    recorded = play(env, agent, steps, keep=("observation",))["observation"]
    network_sparse = timed(with_sparse(agent, True, bare_network(trainer, batch, steps, recorded)), args.iterations)
    rollout = timed(lambda: play_episode(env, agent.policy, steps, grad=True), args.iterations)
    no_graph = timed(lambda: play_episode(env, agent.policy, steps), args.iterations)
    fast = timed(lambda: play(env, agent, steps), args.iterations)
    random_policy = timed(lambda: env.rollout(steps, break_when_any_done=False), 1)
    policy = timed(policy_alone(trainer, env, steps), args.iterations)
    rows = [
        (f"iteration, {configured}, as configured (fast, sparse)", iteration),
        ("  fast episode (sparse, no graph)", fast),
        ("iteration, plain path (TorchRL loop, dense LSTM)", iterations["plain"]),
        ("iteration, fast episode, dense LSTM", iterations["fast_dense"]),
        ("iteration, fast, sparse, gradient=rollout", iterations["rollout"]),
        ("iteration, fast, sparse, gradient=recompute", iterations["recompute"]),
        ("plain rollout with the policy (graph kept)", rollout),
        ("plain rollout with the policy (no graph)", no_graph),
        ("rollout with random actions (env only)", random_policy),
        ("policy alone, 120 sequential steps (no env)", policy),
        (f"iteration, {configured}, fast, dense, oneDNN's LSTM kernel", iteration_kernels["onednn"]),
        ("  the same again, PyTorch's own (the default)", iteration_kernels["native"]),
        ("bare network forward + backward (dense)", network),
        ("  the same with oneDNN's LSTM kernel", network_kernels["onednn"]),
        ("  sparse product, recorded observations", network_sparse),
    ]
    print(
        f"batch {batch}, hidden {agent.hidden_size}, egocentric radius {args.egocentric_radius}, {steps} steps, "
        f"{args.threads} threads"
    )
    for name, seconds in rows:
        print(f"{name:<52} {seconds:8.3f} s")
    print(
        json.dumps(
            {
                "batch": batch,
                "hidden": agent.hidden_size,
                "egocentric_radius": args.egocentric_radius,
                "threads": args.threads,
                "iteration_s": round(iteration, 4),
                "network_fwd_bwd_s": round(network, 4),
                "gradient": configured,
                "plain_iteration_s": round(iterations["plain"], 4),
                "fast_dense_iteration_s": round(iterations["fast_dense"], 4),
                "speedup_vs_plain": round(iterations["plain"] / iteration, 3),
                "speedup_fast_dense_vs_plain": round(iterations["plain"] / iterations["fast_dense"], 3),
                "iteration_rollout_s": round(iterations["rollout"], 4),
                "iteration_recompute_s": round(iterations["recompute"], 4),
                "fast_rollout_s": round(fast, 4),
                "rollout_s": round(rollout, 4),
                "no_graph_rollout_s": round(no_graph, 4),
                "env_only_rollout_s": round(random_policy, 4),
                "policy_alone_s": round(policy, 4),
                "network_onednn_s": round(network_kernels["onednn"], 4),
                "network_sparse_fwd_bwd_s": round(network_sparse, 4),
                "iteration_onednn_s": round(iteration_kernels["onednn"], 4),
                "iteration_native_s": round(iteration_kernels["native"], 4),
                "overhead_vs_sparse_network": round(iteration / network_sparse, 3),
                "overhead_floor_recompute": round((network + policy) / network, 3),
                "overhead": round(iteration / network, 3),
            }
        )
    )


if __name__ == "__main__":
    main()

"""How large is the gradient that a graph-carrying advantage sends into the shared LSTM?

TorchRL's A2CLoss, given a rollout without an ``advantage`` entry, runs its value estimator
with the critic's parameters detached, but not its input. Our critic reads ``embed``, the
output of the LSTM the actor shares, so the advantage then carries the LSTM's graph and the
policy loss ``-mean(log_prob * advantage)`` trains the LSTM through the value. Before
``502a27c`` (2026-12-14) the trainer did exactly that. This prints the norm of the LSTM's gradient of A2CLoss's
objective both ways, on one fresh rollout of a starting task (weights at initialisation),
then one JSON line.

    python scripts/advantage_graph.py [--task kill_cows] [overrides...]
"""

import argparse
import json
import os
import tempfile

import torch
from hydra import compose, initialize_config_dir

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.curriculum import tile
from obelisk.tasks.library import starting_tasks
from obelisk.train.agent import AgentTrainer

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", default="kill_cows")
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    torch.set_num_threads(1)
    scratch = tempfile.mkdtemp(prefix="advantage-graph-")  # a run directory nothing is kept in
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose(
            "config",
            overrides=[
                "logger=none",
                f"run_dir={scratch}",
                "thinking=none",
                "curriculum.n_tasks=2",
                "curriculum.replicas=50",
                *args.overrides,
            ],
        )
    trainer = AgentTrainer(cfg, os.path.join(scratch, "unused.pt"))
    trainer.pool.set_tasks(tile([t for t in starting_tasks() if t.name == args.task], trainer.pool.n_tasks))
    lstm = list(trainer.agent.lstm.parameters())
    norms = {}
    for way in ("graph_carrying", "graph_free"):
        rollout = trainer._play(trainer.pool.tasks, 7, reuse=False)
        trainer.agent.embed_episodes(rollout)
        if way == "graph_free":
            trainer._write_advantage(rollout)  # what the trainer does (502a27c)
        gradient = torch.autograd.grad(trainer.loss(rollout)["loss_objective"], lstm)
        norms[way] = round(float(torch.cat([g.flatten() for g in gradient]).norm()), 4)
        print(f"{way:16s} LSTM gradient norm of the policy objective: {norms[way]}")
    print(json.dumps({"task": args.task, **norms, "ratio": round(norms["graph_carrying"] / norms["graph_free"], 1)}))


if __name__ == "__main__":
    main()

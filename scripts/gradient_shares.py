"""How much of the shared LSTM's gradient comes from each loss term?

Plays one training episode on the configured starting tasks (or a training checkpoint's pool),
writes the trainer's advantages, and prints the norm of each A2C term's gradient (policy
objective, critic, entropy) on the LSTM that the actor and the critic share, and on the whole
net; last, one JSON line. The critic's share was ~460x the policy's on the layout set
(``782b8c7``, 2026-12-16), which is why ``experiment=research/staged`` weighs the critic 0.01
(``docs/findings.md``).

    python scripts/gradient_shares.py experiment=research/layout
    python scripts/gradient_shares.py --agent <run_dir>/agent_training.pt experiment=research/layout
    python scripts/gradient_shares.py experiment=research/layout agent.loss.critic_coeff=0.01
"""

import argparse
import json
import os
import tempfile

import torch
from hydra import compose, initialize_config_dir

import obelisk.schema  # noqa: F401  registers the config schema
from obelisk.train.agent import AgentTrainer
from obelisk.checkpoint import load_checkpoint

CONF = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "conf")
TERMS = ("loss_objective", "loss_critic", "loss_entropy")


def gradient_norms(trainer: AgentTrainer, seed: int = 0) -> dict:
    """``{term: {"lstm": norm, "all": norm}}`` of each loss term's gradient on one episode."""
    rollout = trainer._play(trainer.pool.tasks, seed, reuse=True)
    trainer.agent.embed_episodes(rollout)
    trainer._write_advantage(rollout)
    losses = trainer.loss(rollout)
    groups = {"lstm": list(trainer.agent.lstm.parameters()), "all": list(trainer.agent.parameters())}
    norms = {}
    for term in TERMS:
        norms[term] = {}
        for name, params in groups.items():
            grads = torch.autograd.grad(losses[term], params, retain_graph=True, allow_unused=True)
            norms[term][name] = float(torch.sqrt(sum((g**2).sum() for g in grads if g is not None)))
    return norms


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--agent", default=None, help="a training checkpoint (agent_training.pt)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument("overrides", nargs="*")
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    scratch = tempfile.mkdtemp(prefix="gradient-shares-")  # a run directory nothing is kept in
    with initialize_config_dir(config_dir=CONF, version_base="1.3"):
        cfg = compose("config", overrides=["logger=none", f"run_dir={scratch}", *args.overrides])
    trainer = AgentTrainer(cfg, args.agent or os.path.join(scratch, "none.pt"))
    if args.agent:
        state = load_checkpoint(args.agent, "agent_training", trainer.signature())
        trainer.agent.load_state_dict(state["agent"])
        trainer.pool.load_state_dict(state["pool"])
    norms = gradient_norms(trainer, args.seed)
    print("| term | grad norm, shared LSTM | grad norm, whole net |\n|---|---|---|")
    for term, by_group in norms.items():
        print(f"| {term} | {by_group['lstm']:.4f} | {by_group['all']:.4f} |")
    ratio = norms["loss_critic"]["lstm"] / max(norms["loss_objective"]["lstm"], 1e-12)
    print(
        json.dumps(
            {
                "agent": args.agent,
                "critic_over_policy_lstm": round(ratio, 2),
                "norms": norms,
                "overrides": args.overrides,
            }
        )
    )


if __name__ == "__main__":
    main()

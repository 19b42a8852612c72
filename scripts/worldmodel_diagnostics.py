r"""World-model diagnostics behind docs/findings.md (E3: "Do imagined mobs vanish?").

    python scripts/worldmodel_diagnostics.py metrics checkpoints/cpu/worldmodel.pt
    python scripts/worldmodel_diagnostics.py free-run checkpoints/cpu/worldmodel.pt \
        [--binarise threshold|sample|counts|moves]
    python scripts/worldmodel_diagnostics.py ed-probe --steps 1500 --gains 5,2,1 --hidden 256 \
        --reward-weight 1 [--kernel 3] [--obs-loss bce]

``metrics`` re-runs ``stage=train_worldmodel``'s held-out evaluation (same seeds, the shipped
agent's episodes). ``free-run`` counts the mobs of the world model and the simulator over a
30-step trial of random actions. ``ed-probe`` trains E/D alone on 500 of the agent's episodes
from several copy-gain initialisations and reports bit error, exact share and mobs kept.
All use the ``cpu`` preset's config (``conf/``) and ``eval.agent_checkpoint``.
"""

import argparse
import json
import os
import time

import torch
from hydra import compose, initialize_config_dir
from tensordict import TensorDict

import obelisk.schema  # noqa: F401  registers the config schema
import obelisk.worldmodel.nets as nets
from obelisk.env import INIT_STATE, GridWorldEnv
from obelisk.env import cells as C
from obelisk.evaluate import load_models
from obelisk.tasks import test_task
from obelisk.tasks.generate import random_tasks
from obelisk.train.worldmodel import agent_episodes, validation_maps
from obelisk.worldmodel import WorldModel, WorldModelEnv, evaluate_worldmodel, load_worldmodel
from obelisk.choices import BINARISATIONS
from obelisk.worldmodel.train import mob_bits, mob_steps, train_autoencoder

CONF = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "conf")


def _config():
    with initialize_config_dir(config_dir=os.path.abspath(CONF), version_base="1.3"):
        return compose("config", overrides=["thinking=simulator", "run_dir=unused"])


def metrics(cfg, checkpoint: str) -> None:
    agent, _ = load_models(cfg, need_worldmodel=False)
    model, _ = load_worldmodel(checkpoint)  # its own sizes: any checkpoint can be diagnosed
    for name, maps in (("heldout", None), ("validation", validation_maps(cfg))):
        held = agent_episodes(
            agent, cfg, cfg.worldmodel.data.eval_episodes, int(cfg.seed) + 13 + (maps is not None), maps
        )
        print(name, json.dumps({k: round(v, 4) for k, v in evaluate_worldmodel(model, held).items()}))


def _count(obs: torch.Tensor, code: int) -> float:
    return obs[..., (code - 1) * C.N_CELLS : code * C.N_CELLS].sum(-1).float().mean().item()


def free_run(cfg, checkpoint: str, binarise: str = "threshold") -> None:
    model, _ = load_worldmodel(checkpoint)  # its own sizes: any checkpoint can be diagnosed
    training = random_tasks(100, torch.Generator().manual_seed(3), withheld=tuple(cfg.curriculum.withheld))
    print("tasks | step | simulator: zombies cows angels agent | world model: zombies cows angels agent")
    for name, tasks, replicas in (("test", [test_task()], 500), ("training", training, 5)):
        sim = GridWorldEnv(tasks, replicas=replicas, seed=1, max_steps=30)
        imagined = WorldModelEnv(model, like=sim, seed=1, binarise=binarise)
        torch.manual_seed(0)
        actions = torch.randint(0, 9, (30, sim.batch_size[0]))
        true = sim.reset()
        seen = imagined.reset(TensorDict({INIT_STATE: sim.initial_state()}, batch_size=sim.batch_size))
        for t in range(30):
            action = torch.nn.functional.one_hot(actions[t], 9).bool()
            true = sim.step(true.set("action", action))["next"]
            seen = imagined.step(seen.set("action", action))["next"]
            if t + 1 in (1, 5, 10, 20, 30):
                counts = [
                    round(_count(td["binary_obs"], c), 2)
                    for td in (true, seen)
                    for c in (C.ZOMBIE, C.COW, C.ANGEL, C.AGENT)
                ]
                print(name, t + 1, *counts)


def ed_probe(
    cfg, steps: int, gains: list[float], hidden: int, reward_weight: float, kernel: int = 0, obs_loss: str = "mse"
) -> None:
    agent, _ = load_models(cfg, need_worldmodel=False)
    train, held = agent_episodes(agent, cfg, 500, seed=101), agent_episodes(agent, cfg, 100, seed=202)
    flat = torch.arange(held.n_transitions)
    s, a, r, s_next = held.transitions(flat // held.trial_steps, flat % held.trial_steps)
    for gain in gains:
        nets.COPY_GAIN_INIT = gain  # read when the decoder is built
        torch.manual_seed(0)
        model = WorldModel(**dict(cfg.worldmodel.sizes, hidden_autoencoder=hidden, decoder_kernel=kernel))
        start = time.time()
        train_autoencoder(model, train, steps, 1e-3, 256, reward_weight=reward_weight, seed=0, obs_loss=obs_loss)
        with torch.no_grad():
            logits = torch.cat(
                [
                    model.decode_logits(
                        s[k : k + 4096],
                        a[k : k + 4096],
                        model.latent_index(s[k : k + 4096], a[k : k + 4096], r[k : k + 4096], s_next[k : k + 4096]),
                    )[0]
                    for k in range(0, len(s), 4096)
                ]
            )
        decoded, (moved, mass) = (logits > 0).float(), mob_steps(s, s_next, torch.sigmoid(logits))
        wrong = (decoded != s_next).float()
        print(
            f"gain {gain} hidden {hidden} kernel {kernel} {obs_loss} reward weight {reward_weight:g}: "
            f"{steps} steps in {time.time() - start:.0f} s, bit error "
            f"{wrong.mean():.5f} (copying {(s != s_next).float().mean():.5f}), exact "
            f"{(wrong.sum(-1) == 0).float().mean():.3f}, mobs kept {mob_bits(decoded) / mob_bits(s_next):.3f}, "
            f"mobs moved {moved / mob_bits(s):.3f}, D's mass next to a mob {mass / mob_bits(s):.3f}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("what", choices=["metrics", "free-run", "ed-probe"])
    parser.add_argument("checkpoint", nargs="?", default="checkpoints/cpu/worldmodel.pt")
    parser.add_argument("--steps", type=int, default=1500)
    parser.add_argument("--gains", default="5")
    parser.add_argument("--hidden", type=int, default=256)
    parser.add_argument("--reward-weight", type=float, default=1.0)
    parser.add_argument("--kernel", type=int, default=0, help="ed-probe: D's local convolution (0: none)")
    parser.add_argument("--obs-loss", default="mse", choices=["mse", "bce"], help="ed-probe: the bits' loss")
    parser.add_argument("--threads", type=int, default=2)
    parser.add_argument(
        "--binarise",
        default="threshold",
        choices=BINARISATIONS,
        help="free-run: how D's output becomes the next observation (threshold: the paper)",
    )
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    cfg = _config()
    if args.what == "metrics":
        metrics(cfg, args.checkpoint)
    elif args.what == "free-run":
        free_run(cfg, args.checkpoint, args.binarise)
    else:
        ed_probe(
            cfg,
            args.steps,
            [float(g) for g in args.gains.split(",")],
            args.hidden,
            args.reward_weight,
            args.kernel,
            args.obs_loss,
        )


if __name__ == "__main__":
    main()

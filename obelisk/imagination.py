"""The imaginations a thinking episode can play its imagined trials in (``obelisk.choices.IMAGINATIONS``).

``simulator``: a copy of the real env's simulator, its rewards optionally overridden inside the
imagination (``thinking.rewards``, the causal experiment); ``worldmodel``: the learnt world model
(``obelisk.worldmodel.WorldModelEnv``); ``encoded``: the simulator seen through the world model's
encoder and decoder. ``obelisk.thinking.ThinkingEnv`` resets each of them from the real env's
initial state at the start of every imagined trial.

>>> from obelisk.tasks import test_task
>>> from obelisk.schema import ThinkingConfig
>>> real = GridWorldEnv([test_task()], replicas=2)
>>> imagined = imagination_for(real, ThinkingConfig(mode="simulator", rewards={"zombie_killed_by_angel": -4.0}), 0)
>>> imagined.batch_size, imagined.rewards.zombie_killed_by_angel, real.rewards.zombie_killed_by_angel
(torch.Size([2]), -4.0, 2.0)
"""

from torchrl.envs import EnvBase

from obelisk.env import GridWorldEnv
from obelisk.schema import ThinkingConfig


def simulator_like(env: GridWorldEnv, seed: int, rewards=None) -> GridWorldEnv:
    """A simulator with ``env``'s tasks, batch and rules (rewards optionally overridden).

    Used as an imagination (reset from the real env's initial state) or as a shadow.
    """
    return GridWorldEnv(env.tasks, **simulator_kwargs(env, seed, rewards))


def simulator_kwargs(env: GridWorldEnv, seed: int, rewards=None) -> dict:
    """``GridWorldEnv``'s arguments but the tasks, for a copy of ``env``."""
    return dict(
        replicas=env.replicas,
        seed=seed,
        device=env.device,
        rewards=rewards if rewards is not None else env.rewards,
        dynamics=env.dynamics,
        max_steps=env.max_steps,
        withheld=env.withheld,
    )


def imagined_rewards(real: GridWorldEnv, thinking: ThinkingConfig) -> dict:
    """The rewards inside a simulator imagination: the real env's, with ``thinking.rewards``
    overriding (None: as in the env)."""
    overrides = {k: v for k, v in thinking.rewards.items() if v is not None}
    return dict(real.settings()["rewards"], **overrides)


def imagination_for(real: GridWorldEnv, thinking: ThinkingConfig, seed: int, worldmodel=None) -> EnvBase:
    """The imagination ``thinking.mode`` names, over ``real``'s batch (``obelisk.choices.IMAGINATIONS``).

    ``worldmodel`` is what ``obelisk.worldmodel.load_worldmodel`` returns; ``thinking.rewards``
    override rewards inside a simulator imagination only (the causal experiment).
    """
    if thinking.mode in ("worldmodel", "encoded") and worldmodel is None:
        raise ValueError(f"thinking={thinking.mode} needs a trained world model (eval.worldmodel_checkpoint)")
    if thinking.mode == "simulator":
        return simulator_like(real, seed=seed + 1, rewards=imagined_rewards(real, thinking))
    if any(v is not None for v in thinking.rewards.values()):
        raise ValueError(f"thinking.rewards overrides need thinking=simulator, not {thinking.mode}")
    from obelisk.worldmodel import EncodedEnv, WorldModelEnv

    if thinking.mode == "worldmodel":
        return WorldModelEnv(worldmodel, real, seed=seed + 1, binarise=thinking.binarise)
    return EncodedEnv(simulator_like(real, seed=seed + 1), worldmodel, binarise=thinking.binarise)

"""The agent's loss: TorchRL's A2C loss with the configured advantage estimator, and the
per-task advantage standardisation (``agent.loss.per_task_advantage``)."""

import torch
from torchrl.objectives import A2CLoss, ValueEstimators

ESTIMATORS = {"gae": ValueEstimators.GAE, "mc": ValueEstimators.TD1}


def standardize_per_task(advantage: torch.Tensor, replicas: int) -> torch.Tensor:
    """Advantages ``[B, T, 1]`` centred and scaled within each task's ``replicas`` envs (env ``i``
    plays task ``i // replicas``), so that a task whose returns swing by tens (zombies) does not
    drown one that pays +1 (fruit behind a door) in the shared gradient.

    >>> adv = torch.tensor([[1.], [3.], [100.], [300.]]).view(4, 1, 1)
    >>> standardize_per_task(adv, replicas=2).view(-1).tolist()
    [-0.7071..., 0.7071..., -0.7071..., 0.7071...]
    """
    by_task = advantage.reshape(advantage.shape[0] // replicas, -1)
    mean, std = by_task.mean(1, keepdim=True), by_task.std(1, keepdim=True)
    return ((by_task - mean) / (std + 1e-8)).reshape(advantage.shape)


def make_loss(agent, cfg) -> A2CLoss:
    """TorchRL's A2C loss over the agent's heads, with the configured advantage estimator."""
    if cfg["advantage"] not in ESTIMATORS:
        raise ValueError(f"agent.loss.advantage={cfg['advantage']!r} is unknown; choose gae or mc")
    loss = A2CLoss(agent.actor, agent.critic, entropy_coeff=cfg["entropy_coeff"],
                   critic_coeff=cfg["critic_coeff"], loss_critic_type="l2")
    params = {"gamma": cfg["gamma"]}
    if cfg["advantage"] == "gae":
        params["lmbda"] = cfg["lmbda"]
    loss.make_value_estimator(ESTIMATORS[cfg["advantage"]], **params)
    return loss

"""The agent's loss: TorchRL's A2C loss with the configured advantage estimator, the
advantage computed without the LSTM's graph, the per-task advantage standardisation
(``agent.loss.per_task_advantage``), the imagined trials' own entropy bonus
(``agent.loss.imagined_entropy_scale``) and reward (``agent.loss.imagined_reward_coeff``)."""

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
    # Per-step losses where the imagined trials' entropy bonus is scaled (``reduce_losses``).
    reduction = None if cfg.get("imagined_entropy_scale", 1.0) == 1.0 else "none"
    loss = A2CLoss(
        agent.actor,
        agent.critic,
        entropy_coeff=cfg["entropy_coeff"],
        critic_coeff=cfg["critic_coeff"],
        loss_critic_type="l2",
        reduction=reduction,
    )
    params = {"gamma": cfg["gamma"]}
    if cfg["advantage"] == "gae":
        params["lmbda"] = cfg["lmbda"]
    loss.make_value_estimator(ESTIMATORS[cfg["advantage"]], **params)
    return loss


def reduce_losses(losses, imagined_steps: int, imagined_entropy_scale: float) -> dict:
    """A2C's losses with every ``loss_*`` term a scalar. Per-step terms ``[B, T]`` (``make_loss``
    with a scale other than 1) are averaged, the entropy bonus of each episode's first
    ``imagined_steps`` steps (its imagined trials) first multiplied by ``imagined_entropy_scale``:
    above 1 the imagined trials are pushed to try more plans while the real trial, which alone
    pays, keeps the agent's own bonus.

    >>> losses = {"loss_entropy": torch.tensor([[-1.0, -1.0, -1.0, -1.0]]), "loss_critic": torch.ones(1, 4)}
    >>> {k: float(v) for k, v in reduce_losses(losses, imagined_steps=2, imagined_entropy_scale=3.0).items()}
    {'loss_entropy': -2.0, 'loss_critic': 1.0}
    """
    out = dict(losses.items())
    for key, value in out.items():
        if key.startswith("loss_") and value.dim() > 0:
            if key == "loss_entropy":
                weight = torch.ones(value.shape[-1], device=value.device)
                weight[:imagined_steps] = imagined_entropy_scale
                value = value * weight
            out[key] = value.mean()
    return out


def loss_reward(rollout, imagined_reward_coeff: float = 0.0) -> torch.Tensor:
    """The reward the loss sees: the real trial's, plus ``imagined_reward_coeff`` times what the
    imagined trials showed (the perceived reward; in the real trial it equals the reward, so
    the real trial is counted once). The paper's coefficient is 0; not in the paper."""
    reward = rollout["next", "reward"]
    if not imagined_reward_coeff:
        return reward
    return reward + imagined_reward_coeff * (rollout["next", "perceived_reward"] - reward)


def write_advantage(rollout, value_estimator, per_task_replicas: int | None = None) -> None:
    """Write ``advantage`` and ``value_target``, computed without a graph, where A2CLoss reads them;
    standardised per task of ``per_task_replicas`` envs when given.

    Left to itself, A2CLoss runs its value estimator on the rollout with the critic's
    parameters detached, but the critic's input ``embed`` comes from the LSTM that the actor
    shares: the advantage then carries the LSTM's graph, and the policy loss
    ``-(log_prob * advantage)`` pushes the LSTM to change every state's value, a gradient
    thousands of times larger than the policy's own (``scripts/advantage_graph.py``).
    """
    keys = ("embed", ("next", "embed"), ("next", "reward"), ("next", "done"), ("next", "terminated"))
    with torch.no_grad():
        values = rollout.select(*keys).detach().clone()
        value_estimator(values)
    advantage = values["advantage"]
    if per_task_replicas:
        advantage = standardize_per_task(advantage, per_task_replicas)
    rollout["advantage"], rollout["value_target"] = advantage, values["value_target"]

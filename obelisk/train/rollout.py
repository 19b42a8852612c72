"""Play one fixed-length episode and keep only the keys asked for.

``EnvBase.rollout`` stacks every key of every step, root and ``next``: at a
batch of 5000 and 120 steps that is gigabytes of duplicated observations.
Here each step keeps a ``select`` of the keys needed (the loss's, or just the
trial summaries for an evaluation), with TorchRL's own ``step_mdp`` in between.
"""

import torch
from tensordict import TensorDictBase
from torchrl.envs import EnvBase
from torchrl.envs.utils import ExplorationType, set_exploration_type, step_mdp

# What the A2C loss reads (``embed`` with its graph when the episode is played with gradients).
LOSS_KEYS = ("observation", "embed", "action", "is_init", "recurrent_state_h", "recurrent_state_c",
             ("next", "reward"), ("next", "done"), ("next", "terminated"), ("next", "truncated"),
             ("next", "trial_return"), ("next", "trial_door_open"), ("next", "perceived_reward"))
SUMMARY_KEYS = (("next", "trial_return"), ("next", "trial_door_open"))


def play_episode(env: EnvBase, policy, n_steps: int, keep=LOSS_KEYS,
                 exploration=ExplorationType.RANDOM, grad: bool = False) -> TensorDictBase:
    """``[B, n_steps]`` tensordict of the ``keep`` keys of an episode from ``env.reset()``.

    ``grad=True`` keeps the policy's autograd graph (a loss can then backpropagate
    through the whole episode without re-running the network).
    """
    steps = []
    with set_exploration_type(exploration), torch.set_grad_enabled(grad):
        td = env.reset()
        for _ in range(n_steps):
            td = env.step(policy(td))
            steps.append(td.select(*keep))
            td = step_mdp(td, keep_other=True, exclude_action=False)
    return torch.stack(steps, dim=len(env.batch_size))

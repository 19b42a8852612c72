"""The sparse input product (``obelisk.agent.sparse``): nn.LSTM's function and gradients, float rounding apart."""

import torch

from obelisk.agent import LSTMActorCritic
from obelisk.agent.sparse import SparseInputProduct, sparse_lstm
from obelisk.env import GridWorldEnv
from obelisk.episode import LOSS_KEYS, play
from obelisk.tasks import test_task
from obelisk.imagination import simulator_like
from obelisk.thinking import ThinkingEnv
from obelisk.train.agent import AgentTrainer


def episode(agent, fast: bool = True, seed: int = 3):
    real = GridWorldEnv([test_task(), test_task().flip_lr()], replicas=3, seed=0, random_flip=True)
    env = agent.wrap_env(ThinkingEnv(real, simulator_like(real, seed=1)))
    env.set_seed(seed)
    torch.manual_seed(seed)
    return play(env, agent, env.base_env.total_steps, fast=fast)


def agent(sparse: bool, hidden: int = 24) -> LSTMActorCritic:
    torch.manual_seed(0)
    probe = GridWorldEnv([test_task()])
    return LSTMActorCritic(probe.observation_spec, probe.action_spec, hidden_size=hidden, sparse_input=sparse)


def test_the_sparse_product_and_its_gradients_are_the_dense_ones():
    generator = torch.Generator().manual_seed(0)
    x = torch.rand(40, 30, generator=generator) * (torch.rand(40, 30, generator=generator) < 0.1)
    x = x.requires_grad_()
    table = torch.randn(30, 8, generator=generator, requires_grad=True)
    weights = torch.randn(40, 8, generator=generator)
    sparse = torch.autograd.grad((SparseInputProduct.apply(x, table) * weights).sum(), [x, table])
    dense = torch.autograd.grad(((x @ table) * weights).sum(), [x, table])
    for s, d in zip(sparse, dense):
        torch.testing.assert_close(s, d)


def test_the_sparse_lstm_over_real_episodes_is_nn_lstms_with_its_gradients():
    net = agent(sparse=False)
    observation = episode(net)["observation"]
    lstm = net.lstm.lstm
    weights = torch.randn(*observation.shape[:2], lstm.hidden_size, generator=torch.Generator().manual_seed(1))
    outputs, grads = [], []
    for run in (lambda: lstm(observation)[0], lambda: sparse_lstm(lstm, observation)):
        out = run()
        outputs.append(out)
        grads.append(torch.autograd.grad((out * weights).sum(), list(lstm.parameters())))
    torch.testing.assert_close(outputs[0], outputs[1])
    for dense, sparse in zip(*grads):
        torch.testing.assert_close(dense, sparse, rtol=1e-4, atol=1e-5)


def test_a_sparse_fast_episode_plays_the_dense_one_and_its_pass_replays_it_exactly():
    """Same actions, observations and rewards as TorchRL's dense loop (rounding flips no sampled action
    here); the embeddings agree to rounding, and the sparse pass over the episode gives the rollout's own."""
    plain, fast = episode(agent(sparse=False), fast=False), episode(sparse_agent := agent(sparse=True))
    for key in LOSS_KEYS:
        if key in ("embed", "recurrent_state_h", "recurrent_state_c"):
            torch.testing.assert_close(plain[key], fast[key])
        else:
            assert torch.equal(plain[key], fast[key]), key
    with torch.no_grad():
        rerun = sparse_agent.embed_episodes(fast.clone())["embed"]
    assert torch.equal(rerun, fast["embed"])


def test_training_with_the_sparse_product_gives_the_dense_gradients(smoke_cfg, tmp_path):
    grads = []
    for sparse in ("false", "true"):
        cfg = smoke_cfg(f"agent.net.sparse_input={sparse}", "train.fast_rollout=false")
        trainer = AgentTrainer(cfg, str(tmp_path / "a.pt"))
        trainer.train_episode()
        grads.append([p.grad.clone() for p in trainer.agent.parameters()])
    for dense, sparse in zip(*grads):
        torch.testing.assert_close(dense, sparse, rtol=1e-4, atol=1e-5)

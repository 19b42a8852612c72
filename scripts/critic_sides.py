"""The critic's value of the test task's first observation, on the map as drawn and mirrored.

Could an agent choose which side of the flipped test task to play by its own value estimate
(``docs/findings.md``)? This gives a deterministic number per side and agent (one env, the
start of the first thinking trial, fresh LSTM state).

    python scripts/critic_sides.py checkpoints/cpu/agent.pt [more agents]
"""

import argparse

import torch

from obelisk.agent.checkpoint import load_agent
from obelisk.env import GridWorldEnv
from obelisk.tasks import test_task
from obelisk.schema import ThinkingConfig
from obelisk.thinking import make_thinking_env


def first_value(path: str, task) -> float:
    real = GridWorldEnv([task], replicas=1)
    agent, _ = load_agent(path, real.observation_spec, real.action_spec)
    td = agent.wrap_env(make_thinking_env(real, ThinkingConfig(mode="simulator"), seed=0)).reset()
    with torch.no_grad():
        return agent.critic(agent.lstm(td))["state_value"].item()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("agents", nargs="+")
    args = parser.parse_args()
    torch.set_num_threads(1)
    print("agent | V drawn | V mirrored")
    for path in args.agents:
        print(path, *(f"{first_value(path, task):.3f}" for task in (test_task(), test_task().flip_lr())))


if __name__ == "__main__":
    main()

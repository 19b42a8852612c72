"""The checkpoint rule (``train.keep``): which weights a training run's ``agent.pt`` holds.

Fixed in the config before the run, and read only from the training-time evaluation, which
plays the benchmark's validation maps (``obelisk.train.metrics``), never a test map:

- ``last``: the last episode's weights;
- ``best_validation``: those of the evaluation with the highest validation score, the mean
  over the benchmark's families of the real trial's reward (ties keep the earlier one). Each
  new best is written to ``agent_best.pt`` at once, so that a resumed run keeps it.

>>> metrics = {"eval/angels_reward": -4.0, "eval/pen_reward": 2.0, "eval/pen_solved": 0.5}
>>> validation_score(metrics, ["angels", "pen"])
-1.0
"""

import math
import os
from collections.abc import Sequence

from obelisk.agent.checkpoint import load_agent_weights

BEST_FILE = "agent_best.pt"


def validation_score(metrics: dict, families: Sequence[str], prefix: str = "eval") -> float:
    """The mean over ``families`` of the real trial's reward on their validation maps."""
    return sum(metrics[f"{prefix}/{name}_reward"] for name in families) / len(families)


class CheckpointRule:
    """Follows the evaluations of one run and keeps what ``train.keep`` says (see the module)."""

    def __init__(self, rule: str, families: Sequence[str], run_dir: str):
        self.rule, self.families, self.path = rule, list(families), os.path.join(run_dir, BEST_FILE)
        self.best = {"episode": None, "score": None, "metrics": {}}

    def consider(self, trainer, metrics: dict) -> float:
        """Score one evaluation of ``trainer``'s agent; write it to ``agent_best.pt`` if it is the best."""
        score = validation_score(metrics, self.families)
        if not math.isfinite(score):
            raise FloatingPointError(f"the validation score at episode {trainer.episode} is {score}")
        if self.rule == "best_validation" and (self.best["score"] is None or score > self.best["score"]):
            self.best = {"episode": trainer.episode, "score": score, "metrics": dict(metrics)}
            trainer.export(self.path, {"episodes": trainer.episode, "kept_by": "train.keep=best_validation"})
        return score

    def choose(self, trainer) -> dict:
        """Load into ``trainer`` the weights the rule keeps; what was kept, for the manifest."""
        if self.rule == "last" or self.best["episode"] is None:
            return {"rule": "last", "episode": trainer.episode}
        load_agent_weights(self.path, trainer.agent)
        trainer.last_eval, trainer.last_eval_episode = self.best["metrics"], self.best["episode"]
        return {"rule": self.rule, "episode": self.best["episode"], "validation_score": self.best["score"]}

    def state_dict(self) -> dict:
        return dict(self.best)

    def load_state_dict(self, state: dict | None) -> None:
        if state:  # checkpoints written before the rule existed hold none
            self.best = dict(state)

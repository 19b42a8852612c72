"""The checkpoint rule ``train.keep``: agent.pt holds the weights of the best validation evaluation,
and a resumed run keeps the best it had found."""

import torch

from obelisk.agent.checkpoint import load_agent_weights
from obelisk.stages import _train_agent
from obelisk.train.agent import AgentTrainer
from obelisk.train.logging import RunLogger
from obelisk.train.keep import validation_score

FAMILIES = "benchmark.families=[pen,armoury]"


def _logger(cfg):
    return RunLogger({"backend": "none", "csv": False}, cfg.run_dir, {}, "g", "run")


def _scores(trainer, episodes: int) -> dict:
    """Train to ``episodes``, evaluating every 2 as the stage does; the score of each evaluation."""
    scores = {}
    while trainer.episode < episodes:
        trainer.step()
        if trainer.episode % 2 == 0:
            scores[trainer.episode] = trainer.evaluate()["eval/validation_score"]
    return scores


def test_best_validation_keeps_the_best_evaluations_weights(smoke_cfg, tmp_path):
    cfg = smoke_cfg("train.keep=best_validation", FAMILIES, "train.episodes=6")
    trainer = AgentTrainer(cfg, str(tmp_path / "agent_training.pt"))
    scores = _scores(trainer, 6)
    best = max(scores, key=lambda e: (scores[e], -e))  # ties: the earlier one
    assert trainer.keep.best["episode"] == best and trainer.keep.best["score"] == scores[best]
    last = {k: v.clone() for k, v in trainer.agent.state_dict().items()}
    kept = trainer.keep.choose(trainer)
    assert kept == {"rule": "best_validation", "episode": best, "validation_score": scores[best]}
    if best != 6:
        assert any(not torch.equal(last[k], v) for k, v in trainer.agent.state_dict().items())


def test_the_stage_exports_the_kept_agent_and_a_resume_remembers_the_best(smoke_cfg, tmp_path):
    cfg = smoke_cfg("train.keep=best_validation", FAMILIES)
    _, first = _train_agent(cfg, _logger(cfg))
    trainer = AgentTrainer(cfg, str(tmp_path / "agent_training.pt"))
    trainer.load()
    assert trainer.keep.best["episode"] is not None
    manifest = torch.load(first["agent"], weights_only=True)["payload"]["manifest"]
    assert manifest["kept"] == {
        "rule": "best_validation",
        "episode": trainer.keep.best["episode"],
        "validation_score": trainer.keep.best["score"],
    }
    assert manifest["evaluated_at_episode"] == trainer.keep.best["episode"]
    exported = AgentTrainer(cfg, str(tmp_path / "other.pt"))
    load_agent_weights(first["agent"], exported.agent)
    best = AgentTrainer(cfg, str(tmp_path / "other.pt"))
    load_agent_weights(str(tmp_path / "agent_best.pt"), best.agent)
    assert all(torch.equal(v, best.agent.state_dict()[k]) for k, v in exported.agent.state_dict().items())


def test_last_keeps_the_last_weights(smoke_cfg, tmp_path):
    cfg = smoke_cfg(FAMILIES)
    trainer = AgentTrainer(cfg, str(tmp_path / "agent_training.pt"))
    _scores(trainer, 4)
    assert trainer.keep.choose(trainer) == {"rule": "last", "episode": 4}
    assert not (tmp_path / "agent_best.pt").exists()


def test_the_validation_score_is_the_mean_real_trial_reward_over_families():
    assert validation_score({"eval/a_reward": 1.0, "eval/b_reward": -3.0, "eval/a_solved": 1.0}, ["a", "b"]) == -1.0

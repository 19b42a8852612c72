"""Obelisk's entry point: ``python run.py [stage=...] [group=option ...] [key=value ...]``.

``python run.py --cfg job`` prints the composed config; ``-m`` runs a sweep.
"""

import hydra
from omegaconf import DictConfig


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
def main(cfg: DictConfig):
    from obelisk.stages import run_stage

    return run_stage(cfg)


if __name__ == "__main__":
    main()

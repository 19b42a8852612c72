"""Obelisk's entry point: ``python run.py [stage=...] [group=option ...] [key=value ...]``.

``python run.py --cfg job`` prints the composed config; ``-m`` runs a sweep. A bad
input prints one line ``error: ...`` and exits 2 (``HYDRA_FULL_ERROR=1`` for the traceback).
"""

import hydra
from omegaconf import DictConfig

from obelisk.config import cli, one_line_errors  # also registers conf/config.yaml's schema


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
@one_line_errors
def main(cfg: DictConfig):
    from obelisk.stages import run_stage

    return run_stage(cfg)


if __name__ == "__main__":
    cli(main)

"""Obelisk's entry point: ``python run.py [stage=...] [group=option ...] [key=value ...]``.

``python run.py --cfg job`` prints the composed config; ``-m`` runs a sweep. A bad
input prints one line ``error: ...`` and exits 2 (``HYDRA_FULL_ERROR=1`` for the traceback).
"""

import hydra
from omegaconf import DictConfig

import obelisk.config  # noqa: F401  registers conf/config.yaml's schema and its checks
from obelisk.errors import cli, one_line_errors


@hydra.main(config_path="conf", config_name="config", version_base="1.3")
@one_line_errors
def main(cfg: DictConfig):
    from obelisk.stages import run_stage

    return run_stage(cfg)


if __name__ == "__main__":
    cli(main)

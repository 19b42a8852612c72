"""Run logging through TorchRL's loggers: CSV always (unless ``logger=none``), plus wandb or TensorBoard.

wandb runs offline by default (``logger.mode=online`` to stream); the runs of one Hydra sweep
share a wandb group, and the whole resolved config is logged. The wandb run's id is kept in
``<run_dir>/wandb_run_id``, so that ``resume=true`` continues the same run.

Rows are held until ``commit``: training commits, and flushes every backend to disk, at each
checkpoint before writing it. A run killed between two checkpoints has then logged exactly the
episodes its last checkpoint holds, and the resumed run logs the rest once (only a kill in the
moment between the commit and the checkpoint's rename would log those episodes twice).
"""

import math
import os
import re
import sys
import time

from tqdm import tqdm

from obelisk.choices import LOGGERS

# How often wandb writes its transaction log (the .wandb file) to disk, and how long ``flush`` waits at most.
WANDB_FLUSH_S = 0.1
WANDB_FLUSH_TIMEOUT_S = 30.0
WANDB_ID_FILE = "wandb_run_id"


def trim_scalar_logs(csv_root: str, last_step: int) -> None:
    r"""Drop the CSV scalar rows logged after ``last_step`` (a resumed run logs them again).

    Call it before this process logs a scalar (TorchRL's CSV logger opens its files on first use).
    Each file is rewritten atomically (write, then rename).

    >>> import tempfile
    >>> root = tempfile.mkdtemp(); os.makedirs(os.path.join(root, "scalars", "train"))
    >>> path = os.path.join(root, "scalars", "train", "loss.csv")
    >>> _ = open(path, "w").write("10,1.0\n20,2.0\n30,3.0\n")
    >>> trim_scalar_logs(root, 20); open(path).read()
    '10,1.0\n20,2.0\n'
    """
    for folder, _, names in os.walk(os.path.join(csv_root, "scalars")):
        for name in (n for n in names if n.endswith(".csv")):
            path = os.path.join(folder, name)
            with open(path) as f:
                rows = f.readlines()
            kept = [row for row in rows if row.strip() and int(row.split(",", 1)[0]) <= last_step]
            if len(kept) != len(rows):
                with open(path + ".tmp", "w") as f:
                    f.writelines(kept)
                os.replace(path + ".tmp", path)


def progress_bar(iterable=None, **kwargs) -> tqdm:
    """A tqdm bar with its rate and time left; redrawn every second in a terminal, every 30 s in a log."""
    kwargs.setdefault("mininterval", 1 if sys.stderr.isatty() else 30)
    return tqdm(iterable, dynamic_ncols=True, **kwargs)


# The training bar's figures (at most 5; the logger has the rest): key -> short name; {n}: the real trial.
POSTFIX = {
    "train/trial1_reward": "t1",
    "train/trial{n}_reward": "t{n}",
    "eval/trial1_reward": "eval t1",
    "eval/trial{n}_reward": "eval t{n}",
    "eval/thinking_value": "thinking",
}


def postfix(metrics: dict) -> dict:
    """The training bar's postfix: the first and the real trial's reward, in training and at the
    last evaluation, and what thinking was worth there.

    >>> postfix({"train/trial1_reward": -1.234, "train/trial4_reward": 2.0, "train/grad_norm": 0.5})
    {'t1': -1.23, 't4': 2.0}
    """
    trials = [int(m.group(1)) for m in map(re.compile(r"train/trial(\d+)_reward$").match, metrics) if m]
    n = max(trials, default=1)
    shown = {}
    for key, name in POSTFIX.items():
        value = metrics.get(key.format(n=n))
        if value is not None and math.isfinite(value):
            shown[name.format(n=n)] = round(float(value), 2)
    return shown


def _read_run_id(run_dir: str) -> str | None:
    path = os.path.join(run_dir, WANDB_ID_FILE)
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        return f.read().strip() or None


def _write_run_id(run_dir: str, run_id: str) -> None:
    path = os.path.join(run_dir, WANDB_ID_FILE)
    with open(path + ".tmp", "w") as f:
        f.write(run_id + "\n")
    os.replace(path + ".tmp", path)


class RunLogger:
    """Fan rows of metrics out to the configured TorchRL loggers, one row per step and call."""

    def __init__(self, logger_cfg: dict, run_dir: str, config: dict, group: str, name: str, resume: bool = False):
        from torchrl.record.loggers import CSVLogger  # here: checking a config need not load TorchRL

        backend = logger_cfg["backend"]
        if backend not in LOGGERS:
            raise ValueError(f"logger.backend={backend!r} is unknown; choose one of {', '.join(LOGGERS)}")
        self.loggers, self.wandb, self.tensorboard, self.rows = [], None, None, []
        if logger_cfg.get("csv", backend == "csv"):
            self.loggers.append(CSVLogger(exp_name="csv", log_dir=run_dir))
        if backend == "wandb":
            self.wandb = _wandb_logger(logger_cfg, run_dir, config, group, name, resume)
            self.loggers.append(self.wandb)
        elif backend == "tensorboard":
            from torchrl.record.loggers import TensorboardLogger

            try:
                self.tensorboard = TensorboardLogger(exp_name=name, log_dir=os.path.join(run_dir, "tb"))
            except ImportError:
                raise ValueError("logger=tensorboard needs the tensorboard package: pip install tensorboard") from None
            self.loggers.append(self.tensorboard)

    def log(self, metrics: dict, step: int) -> None:
        """Hold one row (a step's metrics) until ``commit``."""
        row = {key: float(value) for key, value in metrics.items() if value is not None}
        if row and self.loggers:
            self.rows.append((step, row))

    def commit(self, flush: bool = True) -> None:
        """Write the held rows, each with one ``log_metrics`` call per backend; ``flush``: and wait until
        they are on disk (CSV writes through at once)."""
        written = bool(self.rows)
        before = self._wandb_file_size()
        for step, row in self.rows:
            for logger in self.loggers:
                logger.log_metrics(row, step=step)
        self.rows = []
        if flush and self.tensorboard is not None:
            self.tensorboard.experiment.flush()
        if flush and written and self.wandb is not None:
            _ = self.wandb.experiment.step  # a round trip: the wandb service has every row logged before it
            self._wait_for_wandb_file(before)

    def _wandb_file_size(self) -> int:
        path = self.wandb.experiment.settings.sync_file if self.wandb is not None else None
        return os.path.getsize(path) if path and os.path.exists(path) else 0

    def _wait_for_wandb_file(self, before: int) -> None:
        """wandb writes its .wandb file every WANDB_FLUSH_S and offers no call to wait for that: the rows
        are on disk once the file has grown past ``before`` and then stays put for longer than that."""
        deadline, size = time.monotonic() + WANDB_FLUSH_TIMEOUT_S, -1
        while time.monotonic() < deadline:
            time.sleep(1.5 * WANDB_FLUSH_S)
            now = self._wandb_file_size()
            if now == size and now > before:
                return
            size = now

    def log_results(self, summary: dict, columns: list[str], rows: list[list], image: str) -> None:
        """An evaluation: ``summary`` figures, a table (``columns``, ``rows``) and a PNG picture."""
        self.commit(flush=False)
        for logger in self.loggers:
            if logger is not self.wandb:
                logger.log_metrics(summary, step=0)
        if self.tensorboard is not None:
            import matplotlib.image

            writer = self.tensorboard.experiment
            lines = [" | ".join(columns), " | ".join("---" for _ in columns)]
            writer.add_text("evaluate/trials", "\n".join(lines + [" | ".join(map(str, r)) for r in rows]))
            writer.add_image("evaluate/trials_png", matplotlib.image.imread(image)[..., :3], dataformats="HWC")
        if self.wandb is not None:
            import wandb

            run = self.wandb.experiment
            run.summary.update(summary)
            run.log(
                {"evaluate/trials": wandb.Table(columns=columns, data=rows), "evaluate/trials_png": wandb.Image(image)}
            )

    def log_gif(self, key: str, path: str) -> None:
        """A GIF file as wandb media (other backends keep only the file in the run directory)."""
        if self.wandb is not None:
            import wandb

            self.wandb.experiment.log({key: wandb.Video(path, format="gif")})

    def close(self, failed: bool = False) -> None:
        """Commit what is held (unless the run ``failed``: a resume logs those steps again) and finish."""
        if not failed:
            self.commit(flush=False)
        if self.tensorboard is not None:
            self.tensorboard.experiment.close()
        if self.wandb is not None:
            self.wandb.experiment.finish(exit_code=2 if failed else 0)


def _wandb_logger(logger_cfg: dict, run_dir: str, config: dict, group: str, name: str, resume: bool):
    """TorchRL's WandbLogger on this run directory's wandb run (``resume``: the one its id file names)."""
    import wandb
    from torchrl.record.loggers import WandbLogger

    os.environ.setdefault("WANDB_SILENT", "true")
    run_id = _read_run_id(run_dir) if resume else None
    logger = WandbLogger(
        exp_name=name,
        offline=logger_cfg.get("mode", "offline") != "online",
        save_dir=run_dir,
        id=run_id,
        project=logger_cfg.get("project", "obelisk"),
        group=group,
        config=config,
        log_env_packages=False,
        settings=wandb.Settings(x_transaction_log_flush_interval=WANDB_FLUSH_S),
    )
    _write_run_id(run_dir, logger.experiment.id)
    return logger

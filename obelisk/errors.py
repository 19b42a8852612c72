"""The command line's errors: an expected error prints ``error: <message>`` in one line and exits 2.

A typo or bad value (``obelisk.config``), a malformed map, a corrupt checkpoint or a non-finite value
raises one of ``EXPECTED_ERRORS``; ``cli`` and ``one_line_errors`` print it as one line naming the input.

>>> one_line(FileNotFoundError(2, "No such file or directory", "agent.pt"))
'agent.pt: No such file or directory'
"""

import functools
import os
import re
import sys
from typing import Any, Callable

from hydra.core.hydra_config import HydraConfig
from hydra.errors import HydraException
from omegaconf import DictConfig
from omegaconf.errors import OmegaConfBaseException

# OSError: a directory or file that cannot be made or read (``hydra.run.dir=/proc/x``, a full disk).
EXPECTED_ERRORS = (ValueError, FloatingPointError, HydraException, OmegaConfBaseException, OSError)


def _omegaconf_line(err: OmegaConfBaseException) -> str:
    head = (str(err).splitlines() or [type(err).__name__])[0].strip()
    key = getattr(err, "full_key", None)
    return f"{head} (key {key})" if key and key not in head else head


def one_line(err: BaseException) -> str:
    """The message of ``err`` in one line; Hydra's lists of options become comma-separated."""
    if isinstance(err, OmegaConfBaseException):
        return _omegaconf_line(err)
    if isinstance(err, OSError) and err.filename is not None:
        return f"{err.filename}: {err.strerror or type(err).__name__}"
    text = str(err).split("\nConfig search path:")[0]
    text = re.sub(r"\n\t", ", ", re.sub(r":\n\t", ": ", text))
    lines = [line.strip() for line in text.splitlines() if line.strip()] or [type(err).__name__]
    if isinstance(err.__cause__, OmegaConfBaseException):  # Hydra wraps what OmegaConf found
        lines[0] = f"{lines[0].rstrip('.')}: {_omegaconf_line(err.__cause__)}"
    return "; ".join(lines)


_REPORT = {"one_line": False}  # set by cli: print expected errors in one line


def one_line_errors(task: Callable[[DictConfig], Any]) -> Callable[[DictConfig], Any]:
    """Decorate the Hydra task function: under ``cli``, an expected error of a single run
    prints one line and exits 2 here, before Hydra adds its own report line. A sweep's
    jobs raise as usual, so that Hydra still runs the other jobs and names the failed one."""

    @functools.wraps(task)
    def wrapped(cfg: DictConfig) -> Any:
        try:
            return task(cfg)
        except EXPECTED_ERRORS as err:
            if not _REPORT["one_line"] or HydraConfig.get().mode.name == "MULTIRUN":
                raise
            _exit_with(err)

    return wrapped


def _exit_with(err: BaseException) -> None:
    print(f"error: {one_line(err)}", file=sys.stderr)
    sys.exit(2)


def cli(main: Callable[[], Any]) -> None:
    """Run a ``@hydra.main`` function; an expected error prints ``error: <message>`` and exits 2.

    ``HYDRA_FULL_ERROR=1`` keeps the full traceback.
    """
    _REPORT["one_line"] = os.environ.get("HYDRA_FULL_ERROR") != "1"
    os.environ["HYDRA_FULL_ERROR"] = "1"  # so that Hydra raises to us instead of printing its report
    try:
        main()
    except EXPECTED_ERRORS as err:
        if not _REPORT["one_line"]:
            raise
        _exit_with(err)

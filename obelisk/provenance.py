"""Which code produced an artefact: the git commit, read once per process.

Light (no torch): ``run_stage`` reads it before validating the config, so that a bad input
still fails before torch loads and the manifests written at the end of a long run name the
code that ran, not a later checkout.
"""

import functools
import os
import subprocess


@functools.lru_cache(maxsize=1)
def code_commit() -> str:
    """The git commit of the code this process runs, ``-dirty`` if tracked files differ from it.

    Cached at the first call (``run_stage`` makes it before any work), so that an artefact
    written at the end of a long run names the code it ran, not a later checkout.
    """
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=here).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"], capture_output=True, text=True, cwd=here
        ).stdout.strip()
    except OSError:
        return ""
    return commit + ("-dirty" if commit and dirty else "")

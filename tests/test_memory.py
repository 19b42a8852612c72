"""obelisk.memory: with glibc, env steps at a large batch stop faulting fresh pages in at every step."""

import json
import platform
import subprocess
import sys

import pytest

from obelisk.memory import keep_freed_blocks

STEPS = """
import json, resource, sys, torch
from tensordict import TensorDict
from obelisk.env import GridWorldEnv
from obelisk.memory import keep_freed_blocks
from obelisk.tasks import test_task
torch.set_num_threads(1)
if sys.argv[1] == "keep":
    keep_freed_blocks()
env = GridWorldEnv([test_task()], replicas=2000)
action = TensorDict({"action": torch.nn.functional.one_hot(torch.zeros(2000, dtype=torch.long), 9)}, [2000])
env.reset()
faults = []
for _ in range(20):  # each output is dropped at the next step, as a loop that copies what it keeps
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    out = env.step(action.clone())
    faults.append(resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before)
print(json.dumps(faults))
"""


def faults_per_step(mode: str) -> list[int]:
    """Minor page faults of each of 20 env steps at batch 2000 in a fresh process (mallopt's
    settings are process-wide and stay)."""
    out = subprocess.run([sys.executable, "-c", STEPS, mode], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="mallopt is glibc's")
def test_kept_blocks_cut_the_page_faults_of_each_step():
    # Under glibc's default most runs fault a whole observation (1,600 pages) in again in two of
    # every three steps, but not every run does, so only the kept side is asserted. Kept, the steps
    # reuse the grown heap's pages; a loaded machine now and then faults one step's worth back in.
    kept = faults_per_step("keep")[-10:]
    assert sum(f > 100 for f in kept) <= 2, kept


def test_it_is_safe_to_call_again():
    first = keep_freed_blocks()
    assert keep_freed_blocks() == first

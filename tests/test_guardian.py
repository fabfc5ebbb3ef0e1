"""Worker processes die with their stage, even when the stage is killed by SIGKILL."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import psutil
import pytest

_STAGE = """
import sys, time
from joblib import Parallel, delayed
from rsn.pipeline.guardian import watch_descendants

if sys.argv[1] == "guarded":
    watch_descendants()
Parallel(n_jobs=2)(delayed(time.sleep)(120) for _ in range(4))
"""


def _children(stage: psutil.Process, marker: str) -> list[psutil.Process]:
    return [
        child for child in stage.children(recursive=True) if marker in " ".join(child.cmdline())
    ]


@pytest.mark.parametrize("guarded", [True, False], ids=["guarded", "control"])
def test_a_killed_stages_workers_are_ended(guarded: bool) -> None:
    stage = subprocess.Popen([sys.executable, "-c", _STAGE, "guarded" if guarded else "bare"])
    workers: list[psutil.Process] = []
    try:
        parent = psutil.Process(stage.pid)
        deadline = time.monotonic() + 120
        while len(workers := _children(parent, "popen_loky_posix")) < 2 or (
            guarded and not _children(parent, "rsn.pipeline.guardian")
        ):
            assert time.monotonic() < deadline, "the stage started no workers or no guardian"
            time.sleep(0.2)
        # The guardian records the stage's descendants twice a second, once it has started
        # (a few seconds on a loaded machine).
        time.sleep(5.0)
        os.kill(stage.pid, signal.SIGKILL)
        stage.wait()
        _, alive = psutil.wait_procs(workers, timeout=30 if guarded else 5)
        if guarded:
            assert alive == [], f"orphaned workers: {[p.pid for p in alive]}"
        else:  # without the guardian, loky's workers outlive their parent
            assert len(alive) == 2
    finally:
        if stage.poll() is None:
            stage.kill()
        for worker in workers:
            if worker.is_running():
                worker.kill()

"""Worker processes die with their stage.

joblib's loky workers (and their sweeps' job processes) outlive a stage killed by SIGKILL: they
are re-parented to init and keep computing, or idle for minutes. :func:`watch_descendants`
starts a small guardian process that records the stage's descendants twice a second and, when
the stage is gone, terminates every one still alive (SIGTERM, then SIGKILL). A recorded process
that stops being a descendant while the stage lives (its own parent, a sweep job, was killed)
is terminated at once.

multiprocessing's and loky's resource trackers are left alone: they exit by themselves once every
worker is gone, after removing the shared-memory files they track.

Run as ``python -m rsn.pipeline.guardian PID``.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time

_POLL_S = 0.5
_GRACE_S = 3.0
_started = False


def watch_descendants() -> None:
    """Start the guardian of this process (once per process)."""
    global _started
    if _started:
        return
    _started = True
    subprocess.Popen(
        [sys.executable, "-m", "rsn.pipeline.guardian", str(os.getpid())],
        stdin=subprocess.DEVNULL,
        stdout=subprocess.DEVNULL,
        close_fds=True,
    )


def guard(pid: int) -> list[int]:
    """Watch process `pid` until it ends, then end its recorded descendants; return their ids."""
    import psutil

    try:
        root = psutil.Process(pid)
    except psutil.NoSuchProcess:
        return []
    me = os.getpid()
    known: dict[int, psutil.Process] = {}
    ended: list[int] = []
    while _alive(root):
        try:
            current = {p.pid: p for p in root.children(recursive=True) if p.pid != me}
        except psutil.NoSuchProcess:
            break
        for child_pid, process in current.items():
            known.setdefault(child_pid, process)
        orphans = [p for child_pid, p in known.items() if child_pid not in current]
        ended += _end(orphans)
        for process in orphans:
            known.pop(process.pid, None)
        time.sleep(_POLL_S)
    return ended + _end(list(known.values()))


def _alive(process) -> bool:
    import psutil

    try:
        return process.is_running() and process.status() != psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return False


def _end(processes: list) -> list[int]:
    import psutil

    alive = [p for p in processes if _alive(p) and not _is_resource_tracker(p)]
    for process in alive:
        with contextlib.suppress(psutil.NoSuchProcess):
            process.terminate()
    _, remaining = psutil.wait_procs(alive, timeout=_GRACE_S)
    for process in remaining:
        with contextlib.suppress(psutil.NoSuchProcess):
            process.kill()
    return [p.pid for p in alive]


def _is_resource_tracker(process) -> bool:
    import psutil

    try:
        return any("resource_tracker" in part for part in process.cmdline())
    except psutil.Error:
        return False


if __name__ == "__main__":
    # Ctrl-C and a group SIGTERM are for the stage; the guardian ends after it.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    ended = guard(int(sys.argv[1]))
    if ended:
        print(
            f"rsn.pipeline.guardian: ended {len(ended)} leftover worker process(es)",
            file=sys.stderr,
        )

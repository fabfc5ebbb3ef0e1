import os
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from rsn.io import (
    atomic_path,
    remove_stale_temporaries,
    remove_stale_temporaries_below,
    write_json,
)


def test_atomic_file_appears_only_on_success(tmp_path: Path) -> None:
    target = tmp_path / "out" / "a.json"
    write_json(target, {"b": 1, "a": [1, 2]})
    assert target.read_text().startswith('{\n  "a"')
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("interrupted")
    assert '"b": 1' in target.read_text()
    assert sorted(p.name for p in target.parent.iterdir()) == ["a.json"]


def test_outputs_get_the_umask_permissions_not_the_temp_files(tmp_path: Path) -> None:
    old = os.umask(0o022)
    try:
        write_json(tmp_path / "a.json", {})
        with atomic_path(tmp_path / "d", directory=True):
            pass
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.json").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "d").stat().st_mode) == 0o755


def test_atomic_directory_replaces_whole_or_not_at_all(tmp_path: Path) -> None:
    target = tmp_path / "set"
    with atomic_path(target, directory=True) as tmp:
        (tmp / "x").write_text("1")
    with pytest.raises(KeyboardInterrupt), atomic_path(target, directory=True) as tmp:
        (tmp / "y").write_text("2")
        raise KeyboardInterrupt
    assert [p.name for p in target.iterdir()] == ["x"]
    assert [p.name for p in tmp_path.iterdir()] == ["set"]


_KILLED_WRITER = """
import os, sys
from rsn.io import atomic_path
with atomic_path(sys.argv[1], directory=True) as tmp:
    (tmp / "half").write_text("x")
    print(tmp, flush=True)
    os.kill(os.getpid(), 9)
"""


def test_a_killed_writers_temporary_is_removed_by_the_next_writer(tmp_path: Path) -> None:
    target = tmp_path / "store"
    killed = subprocess.run(
        [sys.executable, "-c", _KILLED_WRITER, str(target)], capture_output=True, text=True
    )
    assert killed.returncode == -9
    left = Path(killed.stdout.strip())
    assert left.is_dir() and left.name.startswith(".store.tmp-")
    old_style = tmp_path / ".store.tmp-k2j4x9"  # named by an earlier version, no pid
    old_style.mkdir()
    other = tmp_path / ".other.tmp-1-x"  # another output's: not this writer's to judge
    other.mkdir()
    with atomic_path(target, directory=True) as tmp:
        (tmp / "whole").write_text("y")
    assert sorted(p.name for p in tmp_path.iterdir()) == [".other.tmp-1-x", "store"]


_LIVE_WRITER = """
import sys, time
from rsn.io import atomic_path
with atomic_path(sys.argv[1]) as tmp:
    print(tmp, flush=True)
    time.sleep(60)
"""


def test_a_live_writers_temporary_is_never_removed(tmp_path: Path) -> None:
    target = tmp_path / "a.json"
    writer = subprocess.Popen(
        [sys.executable, "-c", _LIVE_WRITER, str(target)], stdout=subprocess.PIPE, text=True
    )
    try:
        live = Path(writer.stdout.readline().strip())
        assert remove_stale_temporaries(target) == []
        # Even under another name (a pid now reused by someone else), the lock protects it.
        renamed = live.with_name(".a.json.tmp-999999999-renamed.json")
        live.rename(renamed)
        assert remove_stale_temporaries(target) == [] and renamed.exists()
    finally:
        writer.kill()
        writer.wait()
    assert remove_stale_temporaries(target) == [renamed]


def test_leftovers_of_killed_hydra_jobs_are_removed_below_a_folder(tmp_path: Path) -> None:
    """A job folder is never written twice: the next Hydra stage sweeps the whole tree."""
    dead = subprocess.run(
        [sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True
    ).stdout.strip()
    job = tmp_path / "multirun/2026-01-01/10-00-00/0/data/augmented"
    job.mkdir(parents=True)
    leftover = job / f".segmentation.tmp-{dead}-abc123"
    (leftover / "inner").mkdir(parents=True)
    kept = job / "segmentation"
    kept.mkdir()
    with atomic_path(job / "live.json") as live:
        live.write_text("{}")
        assert remove_stale_temporaries_below(tmp_path) == [leftover]
        assert live.exists() and kept.exists()

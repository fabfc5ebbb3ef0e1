"""Atomic file output: a reader never sees a half-written file or folder.

Every writer in the pipeline goes through :func:`atomic_path`: the data is written to a
temporary sibling and renamed into place only when the writer finished without error, so an
interrupted run leaves the previous output (or nothing), never a truncated one.

A run killed by SIGKILL cannot remove its temporary (``.NAME.tmp-PID-*``, 1.3 GB for an augmented
set). Each temporary is held under an exclusive ``flock`` by the process that writes it (the
kernel drops the lock when that process dies, however it dies), so the next writer of the same
output removes every sibling temporary whose lock is free and whose process is gone, and never a
live run's. A Hydra job folder is never written twice, so a Hydra stage sweeps the job folders
below it for such leftovers as it starts (:func:`remove_stale_temporaries_below`).
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import hashlib
import json
import os
import re
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, *, directory: bool = False) -> Iterator[Path]:
    """Yield a temporary path next to `path`, renamed onto `path` when the block succeeds.

    Parameters
    ----------
    path : path-like
        Final location of the file or folder.
    directory : bool, keyword-only
        Yield an (empty, existing) temporary folder instead of a file path.

    Notes
    -----
    The temporary sibling lives in the same folder, so the final ``os.replace`` is a rename on
    one file system. An existing folder at `path` is replaced whole. Temporaries of `path` left
    by killed runs are removed first (see the module docstring).
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(final)
    with _temporary(final, directory=directory) as tmp:
        yield tmp
        # mkstemp/mkdtemp create private (0600/0700) paths; outputs get the usual permissions.
        tmp.chmod((0o777 if directory else 0o666) & ~_umask())
        if directory and final.exists():
            shutil.rmtree(final)
        os.replace(tmp, final)


@contextlib.contextmanager
def scratch_dir(near: str | os.PathLike) -> Iterator[Path]:
    """A locked temporary folder beside `near` (same file system), always removed at the end."""
    final = Path(near)
    final.parent.mkdir(parents=True, exist_ok=True)
    with _temporary(final, directory=True) as tmp:
        yield tmp


def _prefix(final: Path) -> str:
    return f".{final.name}.tmp-"


@contextlib.contextmanager
def _temporary(final: Path, *, directory: bool) -> Iterator[Path]:
    prefix = f"{_prefix(final)}{os.getpid()}-"
    if directory:
        tmp = Path(tempfile.mkdtemp(prefix=prefix, dir=final.parent))
        fd = os.open(tmp, os.O_RDONLY)
    else:
        fd, name = tempfile.mkstemp(prefix=prefix, dir=final.parent, suffix=final.suffix)
        tmp = Path(name)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield tmp
    finally:
        _remove(tmp)
        os.close(fd)


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def remove_stale_temporaries(final: str | os.PathLike) -> list[Path]:
    """Remove the temporaries of `final` left by dead writers; return what was removed.

    A temporary is stale when nobody holds its lock and the process named in its name is gone
    (a live process that has just created it but not yet locked it is left alone).
    """
    final = Path(final)
    removed = []
    for candidate in final.parent.glob(_prefix(final) + "*"):
        if _owner_alive(candidate.name.removeprefix(_prefix(final))) or _locked(candidate):
            continue
        _remove(candidate)
        removed.append(candidate)
    return removed


# ``.NAME.tmp-PID-RANDOM``: what :func:`_temporary` creates.
_TEMPORARY = re.compile(r"\..+\.tmp-(\d+-.*)")


def remove_stale_temporaries_below(root: str | os.PathLike) -> list[Path]:
    """Remove every temporary left by a dead writer anywhere below `root`; return them."""
    removed = []
    for folder, dirs, files in os.walk(root):
        for name in [*dirs, *files]:
            match = _TEMPORARY.fullmatch(name)
            candidate = Path(folder) / name
            if match and not _owner_alive(match.group(1)) and not _locked(candidate):
                _remove(candidate)
                removed.append(candidate)
        dirs[:] = [name for name in dirs if not _TEMPORARY.fullmatch(name)]
    return removed


def _owner_alive(suffix: str) -> bool:
    pid = suffix.split("-", 1)[0]
    if not pid.isdigit():
        return False
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _locked(path: Path) -> bool:
    try:
        fd = os.open(path, os.O_RDONLY)
    except OSError:
        return True  # vanished or unreadable: not ours to remove
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError as error:
        if error.errno in (errno.EWOULDBLOCK, errno.EAGAIN):
            return True
        raise
    finally:
        os.close(fd)
    return False


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def write_json(path: str | os.PathLike, data: Any) -> None:
    """Write `data` as indented, key-sorted JSON, atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")


def write_text(path: str | os.PathLike, text: str) -> None:
    """Write `text` (UTF-8), atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def sha256_of(path: str | os.PathLike) -> str:
    """Hex sha256 of the file at `path`, read in 1 MiB blocks."""
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(1 << 20):
            digest.update(block)
    return digest.hexdigest()

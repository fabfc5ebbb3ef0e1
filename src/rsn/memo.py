"""Per-unit memos: a study killed at 90 % resumes at 90 %, not at zero.

A study is a parallel loop over independent units (a scene, a tray under one protocol, a probe).
A :class:`Memo` is a folder holding each finished unit's result under a key that names everything
that determines it, so a rerun reads the units it already has and computes only the others:

key
    sha256 of the canonical JSON (sorted keys, floats written exactly) of the unit's name, the
    digest of its code and the unit's inputs. The inputs are the unit function's keyword
    arguments, the same dict the function is then called with (:meth:`Memo.__call__`), so the
    key holds exactly what the unit receives: a caller strips what the unit must not depend on
    (a study's scene count) from its arguments, and a unit that read it would fail, not go stale.
    The code digest (:func:`code_digest`) is the sha256 of the unit function's module and of every
    ``rsn`` module it imports, transitively, plus the installed versions of the named
    distributions (pybullet, numpy, ...): an edit of the science invalidates its units.
entry
    ``<folder>/<key>.pkl``: the magic ``rsn-memo1``, the payload's sha256 (32 bytes) and length
    (8 bytes, big-endian), then the payload (the pickled result; pandas keeps every dtype), written
    atomically (:func:`rsn.io.atomic_path`). An entry that is truncated, altered or unreadable is
    reported (file and what is wrong), deleted and recomputed; the memo is a cache, never a
    result, so a stage's outputs are the same with or without it.

The lookup and the write happen inside the worker that computes the unit (a joblib or Dask
task), so the units a killed run finished are on disk. A worker returns a :class:`Outcome`
(the result, whether it came from the memo, any problem with the entry it found), and the stage
reports them in its own log (:meth:`Memo.report`), wherever the workers ran.
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import importlib.metadata
import json
import logging
import math
import pickle
import sys
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from rsn.io import atomic_path, remove_stale_temporaries_below

MAGIC = b"rsn-memo1"
_HEADER = len(MAGIC) + 32 + 8
_PACKAGE = Path(__file__).resolve().parent  # src/rsn


@dataclasses.dataclass(frozen=True)
class Outcome:
    """What a worker hands back: the unit's `value`, whether it was a `hit`, any `problem`."""

    value: Any
    hit: bool
    problem: str | None = None


class Memo:
    """The memo of unit function `unit` in `folder` (see the module docstring).

    Parameters
    ----------
    folder : path-like
        The memo's folder (created when the first entry is written); made absolute, so that a
        Dask worker with another working directory finds it.
    unit : callable
        A module-level function, called with keyword arguments only.
    packages : iterable of str, keyword-only
        Distributions whose installed versions are part of the code digest.
    """

    def __init__(self, folder: str | Path, unit: Callable, *, packages: Iterable[str] = ()):
        self.folder = Path(folder).resolve()
        self.unit = unit
        self.name = f"{unit.__module__}.{unit.__qualname__}"
        self.code = code_digest(unit.__module__, packages=packages)
        if self.folder.is_dir():  # temporaries of workers killed mid-write
            remove_stale_temporaries_below(self.folder)

    def key(self, inputs: Mapping[str, Any]) -> str:
        """The key of the unit called with `inputs`."""
        return key_of({"unit": self.name, "code": self.code, "inputs": inputs})

    def path(self, inputs: Mapping[str, Any]) -> Path:
        """The entry of the unit called with `inputs`."""
        return self.folder / f"{self.key(inputs)}.pkl"

    def __call__(self, **inputs: Any) -> Outcome:
        """In the worker: the stored result of ``unit(**inputs)``, or compute and store it."""
        path = self.path(inputs)
        found, value, problem = read_entry(path)
        if found:
            return Outcome(value, True)
        value = self.unit(**inputs)
        write_entry(path, value)
        return Outcome(value, False, problem)

    def report(self, outcomes: list[Outcome], log: logging.Logger, what: str) -> dict[str, int]:
        """Log each bad entry (one warning line each) and the hit count; the counts, by name."""
        for outcome in outcomes:
            if outcome.problem:
                log.warning("memo: %s; deleted and recomputed", outcome.problem)
        hits = sum(outcome.hit for outcome in outcomes)
        log.info(
            "memo %s: %d of %d %s computed, %d read back",
            self.folder,
            len(outcomes) - hits,
            len(outcomes),
            what,
            hits,
        )
        return {"memo_computed": len(outcomes) - hits, "memo_reused": hits}


def key_of(data: Any) -> str:
    """sha256 of the canonical JSON of `data` (:func:`canonical`)."""
    text = json.dumps(canonical(data), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


def canonical(value: Any) -> Any:
    """`value` as plain JSON data, one spelling per value.

    Mappings (string keys), sequences, strings, booleans, ints, floats (NaN and infinities as
    tagged strings), numpy scalars and arrays (dtype, shape and every element), dataclasses
    (class name and fields) and None. Anything else is a ``TypeError``: a key must not hold
    something whose printed form could change without its value changing.
    """
    if value is None or isinstance(value, bool | str):
        return value
    if isinstance(value, int | np.integer) and not isinstance(value, np.bool_):
        return int(value)
    if isinstance(value, float | np.floating):
        value = float(value)
        return value if math.isfinite(value) else {"float": repr(value)}
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.ndarray):
        return {
            "ndarray": value.dtype.str,
            "shape": list(value.shape),
            "data": canonical(value.ravel().tolist()),
        }
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        fields = {f.name: canonical(getattr(value, f.name)) for f in dataclasses.fields(value)}
        return {"dataclass": type(value).__qualname__, "fields": fields}
    if isinstance(value, Mapping):
        if not all(isinstance(key, str) for key in value):
            raise TypeError(f"memo key: mapping keys must be strings, got {list(value)}")
        return {key: canonical(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [canonical(item) for item in value]
    raise TypeError(f"memo key: cannot key a {type(value).__name__}")


def code_digest(*modules: str, packages: Iterable[str] = ()) -> str:
    """sha256 of the source of `modules` and their transitive ``rsn`` imports, and of the
    installed versions of `packages` (and Python's)."""
    digest = hashlib.sha256()
    for path in sorted(rsn_sources(modules)):
        digest.update(str(path.relative_to(_PACKAGE.parent)).encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    versions = {"python": sys.version.split()[0]}
    for package in sorted(packages):
        try:
            versions[package] = importlib.metadata.version(package)
        except importlib.metadata.PackageNotFoundError:
            versions[package] = None
    digest.update(json.dumps(versions, sort_keys=True).encode())
    return digest.hexdigest()


def rsn_sources(modules: Iterable[str]) -> set[Path]:
    """The files of `modules` (``rsn.*`` names) and of every ``rsn`` module they import."""
    seen: set[Path] = set()
    stack = [path for name in modules for path in _files(name)]
    seen.update(stack)
    while stack:
        tree = ast.parse(stack.pop().read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            names: list[str] = []
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            for path in (p for name in names for p in _files(name)):
                if path not in seen:
                    seen.add(path)
                    stack.append(path)
    return seen


def _files(module: str) -> list[Path]:
    if module != "rsn" and not module.startswith("rsn."):
        return []
    base = _PACKAGE.parent.joinpath(*module.split("."))
    return [p for p in (base.with_suffix(".py"), base / "__init__.py") if p.is_file()]


def write_entry(path: Path, value: Any) -> None:
    """Store `value` at `path` (header and pickled payload), atomically."""
    payload = pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL)
    header = MAGIC + hashlib.sha256(payload).digest() + len(payload).to_bytes(8, "big")
    with atomic_path(path) as tmp:
        tmp.write_bytes(header + payload)


def read_entry(path: Path) -> tuple[bool, Any, str | None]:
    """``(found, value, problem)``: a sound entry's value; a bad one is deleted and named.

    `problem` is None when the entry is sound or absent, else ``"<path>: <what is wrong>"``.
    """
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        return False, None, None
    problem = _check(data)
    if problem is None:
        try:
            return True, pickle.loads(data[_HEADER:]), None
        except Exception as error:  # a payload this code can no longer load
            problem = f"payload does not unpickle ({type(error).__name__}: {error})"
    path.unlink(missing_ok=True)
    return False, None, f"{path}: {problem}"


def _check(data: bytes) -> str | None:
    if len(data) < _HEADER:
        return f"truncated header ({len(data)} of {_HEADER} bytes)"
    if not data.startswith(MAGIC):
        return f"not a memo entry (starts {data[: len(MAGIC)]!r}, expected {MAGIC!r})"
    expected = int.from_bytes(data[_HEADER - 8 : _HEADER], "big")
    payload = data[_HEADER:]
    if len(payload) != expected:
        return f"payload of {len(payload)} bytes, header says {expected} (truncated?)"
    if hashlib.sha256(payload).digest() != data[len(MAGIC) : len(MAGIC) + 32]:
        return "payload checksum mismatch (corrupt)"
    return None

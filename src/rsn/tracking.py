"""MLflow tracking for pipeline stages: one run per stage execution.

The stage's own outputs never depend on tracking: every MLflow call is guarded, and a failing
store (unreachable server, locked database) costs a warning, not the stage. ``mlflow`` is
imported lazily because importing it takes seconds, which library modules must not pay.

The store is ``cfg.tracking.uri`` (default: the embedded ``sqlite:///mlflow.db`` at the repository
root, git-ignored) unless the environment variable ``MLFLOW_TRACKING_URI`` is set.
"""

from __future__ import annotations

import contextlib
import logging
import os
import subprocess
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)


def flatten(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Flatten nested mappings into ``{"a.b.c": leaf}``; lists stay leaves."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            flat.update(flatten(value, f"{name}."))
        else:
            flat[name] = value
    return flat


def numeric_leaves(tree: Mapping[str, Any]) -> dict[str, float]:
    """The finite numeric leaves of `tree` (bools excluded), flattened: what MLflow takes."""
    return {
        key: float(value)
        for key, value in flatten(tree).items()
        if isinstance(value, int | float) and not isinstance(value, bool) and value == value
    }


def git_commit() -> str:
    """The checked-out commit (with ``-dirty`` when the tree has changes), or ``unknown``."""
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return f"{commit}-dirty" if dirty else commit


class StageRun:
    """Handle on the active MLflow run; every method is a no-op when tracking is off or broken."""

    def __init__(self, mlflow: Any | None) -> None:
        self._mlflow = mlflow
        self.run_id: str | None = None

    def _guard(self, what: str, fn, *args, **kwargs) -> None:
        if self._mlflow is None:
            return
        try:
            fn(*args, **kwargs)
        except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
            log.warning("MLflow %s failed (%s); the stage's outputs are unaffected", what, error)

    def log_metrics(self, metrics: Mapping[str, Any]) -> None:
        """Log every finite numeric leaf of the (nested) `metrics`."""
        if self._mlflow is not None:
            self._guard("log_metrics", self._mlflow.log_metrics, numeric_leaves(metrics))

    def log_artifact(self, path: str | os.PathLike) -> None:
        """Log a file or a folder as run artifacts."""
        if self._mlflow is None:
            return
        path = Path(path)
        if path.is_dir():
            self._guard("log_artifacts", self._mlflow.log_artifacts, str(path), path.name)
        elif path.exists():
            self._guard("log_artifact", self._mlflow.log_artifact, str(path))


def _creation_lock(uri: str):
    """Serialise the first use of an embedded SQLite store.

    The first process to open a new ``mlflow.db`` creates its tables; two Hydra multirun jobs
    doing so at once corrupt it, so they take turns on a lock file beside the database.
    """
    if not uri.startswith("sqlite:///"):
        return contextlib.nullcontext()
    from filelock import FileLock

    return FileLock(uri.removeprefix("sqlite:///") + ".lock", timeout=120)


def _params(config: Mapping[str, Any]) -> dict[str, str]:
    # MLflow caps a param value at 6000 characters; a long list is still worth keeping, cut.
    return {key: str(value)[:6000] for key, value in flatten(config).items()}


@contextlib.contextmanager
def stage_run(
    stage: str, config: Mapping[str, Any], tracking: Mapping[str, Any]
) -> Iterator[StageRun]:
    """Open an MLflow run named after `stage`, logging `config` as its params.

    Parameters
    ----------
    stage : str
        DVC stage name; also the run name and the ``dvc.stage`` tag.
    config : mapping
        The stage's resolved configuration (logged flattened as params).
    tracking : mapping
        ``{"enabled": bool, "uri": str, "experiment": str}`` (``conf/tracking/``).
    """
    if not tracking.get("enabled", True):
        yield StageRun(None)
        return
    uri = os.environ.get("MLFLOW_TRACKING_URI") or tracking["uri"]
    try:
        import mlflow

        mlflow.set_tracking_uri(uri)
        with _creation_lock(uri):
            mlflow.set_experiment(tracking["experiment"])
        active = mlflow.start_run(
            run_name=stage,
            tags={"git.commit": git_commit(), "dvc.stage": stage},
        )
    except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
        log.warning("MLflow unavailable (%s); continuing without tracking", error)
        yield StageRun(None)
        return
    run = StageRun(mlflow)
    run.run_id = active.info.run_id
    run._guard("log_params", mlflow.log_params, _params(config))
    status = "FAILED"
    try:
        yield run
        status = "FINISHED"
    finally:
        run._guard("end_run", mlflow.end_run, status)

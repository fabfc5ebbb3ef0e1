"""MLflow tracking for pipeline stages: one run per stage execution.

The stage's own outputs never depend on tracking: every MLflow call is guarded, and a failing
store (unreachable server, locked database) costs a warning, not the stage. Importing ``mlflow``
and opening the store take seconds, so library modules never import it, and a stage does both
in a background thread while it computes; what it logs is buffered and sent in batches when
the stage ends.

The store is ``cfg.tracking.uri`` (default: the embedded ``sqlite:///mlflow.db`` at the repository
root, git-ignored) unless the environment variable ``MLFLOW_TRACKING_URI`` is set.
"""

from __future__ import annotations

import contextlib
import logging
import os
import subprocess
import threading
import time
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
    """Buffer of what one stage logs, sent to MLflow when the stage ends.

    Every method is a no-op when tracking is off; a store that cannot be opened or written
    costs one warning.
    """

    def __init__(self, opener: _Opener | None) -> None:
        self._opener = opener
        self._metrics: dict[str, float] = {}
        self._artifacts: list[Path] = []
        self.run_id: str | None = None

    def log_metrics(self, metrics: Mapping[str, Any]) -> None:
        """Log every finite numeric leaf of the (nested) `metrics`."""
        self._metrics.update(numeric_leaves(metrics))

    def log_artifact(self, path: str | os.PathLike) -> None:
        """Log a file, or a folder as a folder of artifacts."""
        self._artifacts.append(Path(path))

    def _close(self, status: str, params: dict[str, str]) -> None:
        if self._opener is None:
            return
        self._opener.join()
        if self._opener.error is not None:
            log.warning("MLflow unavailable (%s); continuing without tracking", self._opener.error)
            return
        client, run_id = self._opener.client, self._opener.run_id
        try:
            from mlflow.entities import Metric, Param

            stamp = int(time.time() * 1000)
            items = [Param(key, value) for key, value in params.items()]
            for start in range(0, len(items), _MAX_PARAMS_PER_BATCH):
                client.log_batch(run_id, params=items[start : start + _MAX_PARAMS_PER_BATCH])
            metrics = [Metric(key, value, stamp, 0) for key, value in self._metrics.items()]
            for start in range(0, len(metrics), _MAX_METRICS_PER_BATCH):
                client.log_batch(run_id, metrics=metrics[start : start + _MAX_METRICS_PER_BATCH])
            for path in self._artifacts:
                if path.is_dir():
                    client.log_artifacts(run_id, str(path), path.name)
                elif path.exists():
                    client.log_artifact(run_id, str(path))
            client.set_terminated(run_id, status)
        except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
            log.warning("MLflow logging failed (%s); the stage's outputs are unaffected", error)
            return
        self.run_id = run_id


_MAX_PARAMS_PER_BATCH = 100
_MAX_METRICS_PER_BATCH = 1000


class _Opener(threading.Thread):
    """Imports mlflow, opens the store and creates the run, off the stage's critical path."""

    def __init__(self, uri: str, experiment: str, stage: str) -> None:
        super().__init__(name="mlflow-opener", daemon=True)
        self.uri, self.experiment, self.stage = uri, experiment, stage
        self.client: Any = None
        self.run_id: str | None = None
        self.error: Exception | None = None

    def run(self) -> None:
        try:
            import mlflow

            self.client = mlflow.MlflowClient(self.uri)
            with _creation_lock(self.uri):
                found = self.client.get_experiment_by_name(self.experiment)
                experiment_id = (
                    found.experiment_id if found else self.client.create_experiment(self.experiment)
                )
            self.run_id = self.client.create_run(
                experiment_id,
                run_name=self.stage,
                tags={"git.commit": git_commit(), "dvc.stage": self.stage},
            ).info.run_id
        except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
            self.error = error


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
    """Track the block as one MLflow run named after `stage`, with `config` as its params.

    Parameters
    ----------
    stage : str
        DVC stage name; also the run name and the ``dvc.stage`` tag.
    config : mapping
        The stage's resolved configuration (logged flattened as params).
    tracking : mapping
        ``{"enabled": bool, "uri": str, "experiment": str}`` (``conf/tracking/``); the
        environment variable ``MLFLOW_TRACKING_URI`` overrides ``uri``.

    Notes
    -----
    The run is FINISHED when the block completes and FAILED when it raises; its ``run_id`` is
    set on the yielded handle once the block has ended and the run was recorded.
    """
    if not tracking.get("enabled", True):
        yield StageRun(None)
        return
    uri = os.environ.get("MLFLOW_TRACKING_URI") or tracking["uri"]
    opener = _Opener(uri, tracking["experiment"], stage)
    opener.start()
    run = StageRun(opener)
    status = "FAILED"
    try:
        yield run
        status = "FINISHED"
    finally:
        run._close(status, _params(config))

"""MLflow tracking for pipeline stages: one run per stage execution.

The stage's own outputs never depend on tracking, and no run is lost silently. A tracking server
(an ``http(s)`` URI) is asked for its health before the stage's work starts; one that does not
answer within :data:`PROBE_S` stops the stage with one line, or, with ``tracking.unreachable =
local``, the run is recorded in the embedded store and a warning prints the command that copies
it to the server later (``python -m rsn.pipeline.tracking push``). A server that fails while the
stage runs costs the same fallback, never the stage's outputs. Any other failing store (a locked
database) costs a warning. Importing ``mlflow`` and opening the store take seconds, so library
modules never import it, and a stage does both in a background thread while it computes; what it
logs is buffered and sent in batches when the stage ends.

The store is ``cfg.tracking.uri`` (default: the embedded ``sqlite:///mlflow.db``, git-ignored)
unless the environment variable ``MLFLOW_TRACKING_URI`` is set. A relative SQLite path is anchored
at the repository root of the *main* checkout (:func:`store_root`), never at the working
directory: a queued DVC experiment runs in a copy under ``.dvc/tmp/exps/`` that is deleted
afterwards, and its runs must land in the same store as every other. Its artifacts go beside the
database (``mlartifacts/``), not under whatever folder the first run happened to start in.

An embedded store is shared by concurrent processes (Hydra multirun jobs, queued experiments):
creating its schema, its experiment and every write take turns on a lock file beside it. A run
whose process died without closing it (``kill -9``) is closed as KILLED by the next stage that
opens the store on the same host.
"""

from __future__ import annotations

import contextlib
import logging
import os
import socket
import subprocess
import threading
import time
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)

_SQLITE = "sqlite:///"
ARTIFACTS = "mlartifacts"
# How long a tracking server may take to answer its health check at a stage's start.
PROBE_S = 5.0
# MLflow's client retries a refused connection seven times with backoff (about four minutes):
# a stage asks once more, then falls back to the embedded store.
_HTTP_DEFAULTS = {
    "MLFLOW_HTTP_REQUEST_MAX_RETRIES": "1",
    "MLFLOW_HTTP_REQUEST_BACKOFF_FACTOR": "1",
    "MLFLOW_HTTP_REQUEST_TIMEOUT": "10",
}


class TrackingUnreachable(ValueError):
    """The tracking server did not answer at the stage's start (a bad setting: one line)."""


def store_root(workspace: str | os.PathLike) -> Path:
    """The folder a relative store path is relative to: the main checkout's root.

    ``$DVC_ROOT`` (DVC sets it to the parent repository for queued experiments) wins; otherwise
    `workspace`, with a DVC temporary workspace (``ROOT/.dvc/tmp/exps/...``) mapped to ``ROOT``.
    """
    root = Path(os.environ.get("DVC_ROOT") or workspace).resolve()
    parts = root.parts
    for i in range(len(parts) - 2):
        if parts[i : i + 3] == (".dvc", "tmp", "exps"):
            return Path(*parts[:i])
    return root


def store_uri(tracking: Mapping[str, Any], root: Path) -> str:
    """The store's URI: ``$MLFLOW_TRACKING_URI`` or ``tracking["uri"]``, a relative SQLite path
    made absolute under `root`."""
    uri = os.environ.get("MLFLOW_TRACKING_URI") or str(tracking["uri"])
    if uri.startswith(_SQLITE) and not uri.startswith(_SQLITE + "/"):
        uri = _anchor(uri, root)
    return uri


def local_uri(tracking: Mapping[str, Any], root: Path) -> str:
    """The embedded store a run falls back to: ``tracking["uri"]`` when it is a SQLite store
    (anchored under `root`), else ``mlflow.db`` in `root`; ``$MLFLOW_TRACKING_URI`` is ignored."""
    uri = str(tracking["uri"])
    if not uri.startswith(_SQLITE):
        uri = _SQLITE + "mlflow.db"
    return uri if uri.startswith(_SQLITE + "/") else _anchor(uri, root)


def _anchor(uri: str, root: Path) -> str:
    return _SQLITE + str(root / uri.removeprefix(_SQLITE))


def probe(uri: str, timeout: float = PROBE_S) -> str | None:
    """Why the tracking server `uri` cannot be used, or ``None`` when it answers (or is not a
    server: a store URI that is not ``http(s)`` has nothing to ask)."""
    import urllib.error
    import urllib.request

    if not uri.startswith(("http://", "https://")):
        return None
    try:
        with urllib.request.urlopen(uri.rstrip("/") + "/health", timeout=timeout):
            return None
    except urllib.error.HTTPError:
        return None  # it answered: a proxy or an older server without /health is still up
    except (urllib.error.URLError, OSError) as error:
        reason = getattr(error, "reason", error)
        return f"does not answer within {timeout:g} s ({reason})"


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
    """The checked-out commit (with ``-dirty`` when the tree has changes), or ``unknown``.

    In a DVC experiment it is the experiment's baseline commit, clean: the tree's changes are
    the experiment itself (its ``-S`` params, what it queued), which DVC commits under the
    experiment's name (the ``dvc.exp_name`` tag).
    """
    if os.environ.get("DVC_EXP_BASELINE_REV"):
        return os.environ["DVC_EXP_BASELINE_REV"]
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

    Every method is a no-op when tracking is off. A store that cannot be opened or written
    costs one warning; when it is a server, the run goes to the embedded store `fallback`
    instead, and ``push_to`` names the server it still has to be copied to.
    """

    def __init__(self, opener: _Opener | None, fallback: str | None = None) -> None:
        self._opener = opener
        self._fallback = fallback
        self._metrics: dict[str, float] = {}
        self._artifacts: list[Path] = []
        self.run_id: str | None = None
        self.uri: str | None = None
        self.push_to: str | None = opener.tags.get(PUSH_TAG) if opener else None

    def log_metrics(self, metrics: Mapping[str, Any]) -> None:
        """Log every finite numeric leaf of the (nested) `metrics`."""
        self._metrics.update(numeric_leaves(metrics))

    def log_artifact(self, path: str | os.PathLike) -> None:
        """Log a file, or a folder as a folder of artifacts."""
        self._artifacts.append(Path(path))

    def _close(self, status: str, params: dict[str, str]) -> None:
        if self._opener is None:
            return
        opener = self._opener
        opener.join()
        try:
            self._send(opener, status, params)
            return
        except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
            if not _is_server(opener.uri) or self._fallback is None:
                log.warning("MLflow unavailable (%s); the stage's outputs are unaffected", error)
                return
            log.warning(
                "MLflow server %s failed (%s); recording the run locally", opener.uri, error
            )
        local = _Opener(
            self._fallback, opener.experiment, opener.stage, opener.tags | {PUSH_TAG: opener.uri}
        )
        local.run()
        try:
            self._send(local, status, params)
        except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
            log.warning("MLflow unavailable (%s); the stage's outputs are unaffected", error)
            return
        self.push_to = opener.uri

    def _send(self, opener: _Opener, status: str, params: dict[str, str]) -> None:
        if opener.error is not None:
            raise opener.error
        client, run_id, uri = opener.client, opener.run_id, opener.uri
        from mlflow.entities import Metric, Param

        stamp = int(time.time() * 1000)
        items = [Param(key, value) for key, value in params.items()]
        metrics = [Metric(key, value, stamp, 0) for key, value in self._metrics.items()]
        with _store_lock(uri):
            for start in range(0, len(items), _MAX_PARAMS_PER_BATCH):
                client.log_batch(run_id, params=items[start : start + _MAX_PARAMS_PER_BATCH])
            for start in range(0, len(metrics), _MAX_METRICS_PER_BATCH):
                client.log_batch(run_id, metrics=metrics[start : start + _MAX_METRICS_PER_BATCH])
        for path in self._artifacts:
            if path.is_dir():
                client.log_artifacts(run_id, str(path), path.name)
            elif path.exists():
                client.log_artifact(run_id, str(path))
        with _store_lock(uri):
            client.set_terminated(run_id, status)
        self.run_id, self.uri = run_id, uri


# The tag of a run recorded in the embedded store while its server was unreachable: the server.
PUSH_TAG = "rsn.push_to"
# The tag a pushed run gets in the embedded store: its id on the server.
PUSHED_TAG = "rsn.pushed_as"


def _is_server(uri: str) -> bool:
    return uri.startswith(("http://", "https://"))


_MAX_PARAMS_PER_BATCH = 100
_MAX_METRICS_PER_BATCH = 1000


class _Opener(threading.Thread):
    """Imports mlflow, opens the store and creates the run, off the stage's critical path."""

    def __init__(self, uri: str, experiment: str, stage: str, tags: Mapping[str, str]) -> None:
        super().__init__(name="mlflow-opener", daemon=True)
        self.uri, self.experiment, self.stage = uri, experiment, stage
        self.tags = dict(tags)
        self.client: Any = None
        self.run_id: str | None = None
        self.error: Exception | None = None

    def run(self) -> None:
        try:
            for name, value in _HTTP_DEFAULTS.items():
                os.environ.setdefault(name, value)
            import mlflow

            # The client creates a new store's schema as it is built: inside the lock, or two
            # jobs starting on a new store run the migrations at once and one of them fails.
            with _store_lock(self.uri):
                self.client = mlflow.MlflowClient(self.uri)
                experiment_id = self._experiment_id()
                close_orphaned_runs(self.client, experiment_id)
                self.run_id = self.client.create_run(
                    experiment_id, run_name=self.stage, tags=self.tags | _process_tags()
                ).info.run_id
        except Exception as error:  # noqa: BLE001 - tracking must never fail the stage
            self.error = error

    def _experiment_id(self) -> str:
        found = self.client.get_experiment_by_name(self.experiment)
        if found is not None:
            return found.experiment_id
        location = None
        if self.uri.startswith(_SQLITE):
            folder = Path(self.uri.removeprefix(_SQLITE)).parent / ARTIFACTS / self.experiment
            location = folder.as_uri()
        return self.client.create_experiment(self.experiment, artifact_location=location)


def _process_tags() -> dict[str, str]:
    """Who runs the stage, so that a later start can tell whether it is still alive."""
    import psutil

    me = psutil.Process()
    return {
        "git.commit": git_commit(),
        "rsn.host": socket.gethostname(),
        "rsn.pid": str(me.pid),
        "rsn.pid_started": repr(me.create_time()),
    }


def close_orphaned_runs(client: Any, experiment_id: str) -> list[str]:
    """Close as KILLED every RUNNING run of this host whose process is gone; return their ids.

    A stage killed by SIGKILL (or a power cut) cannot close its run; its process id and start
    time, recorded as tags, tell a later stage that it will never finish. Runs of other hosts
    are left alone (their processes cannot be checked from here).
    """
    import psutil

    host = socket.gethostname()
    closed = []
    runs = client.search_runs(
        [experiment_id], filter_string="attributes.status = 'RUNNING'", max_results=1000
    )
    for stale in runs:
        tags = stale.data.tags
        if tags.get("rsn.host") != host or "rsn.pid" not in tags:
            continue
        try:
            alive = repr(psutil.Process(int(tags["rsn.pid"])).create_time()) == tags.get(
                "rsn.pid_started"
            )
        except psutil.NoSuchProcess:
            alive = False
        if not alive:
            client.set_tag(stale.info.run_id, "rsn.closed_by", "next start: its process is gone")
            client.set_terminated(stale.info.run_id, "KILLED")
            closed.append(stale.info.run_id)
    if closed:
        log.warning("closed %d run(s) left RUNNING by killed stages as KILLED", len(closed))
    return closed


def _store_lock(uri: str):
    """Serialise the writers of an embedded SQLite store (a lock file beside the database)."""
    if not uri.startswith(_SQLITE):
        return contextlib.nullcontext()
    from filelock import FileLock

    return FileLock(uri.removeprefix(_SQLITE) + ".lock", timeout=120)


def _params(params: Mapping[str, Any]) -> dict[str, str]:
    # MLflow caps a param value at 6000 characters; a long list is still worth keeping, cut.
    return {key: str(value)[:6000] for key, value in flatten(params).items()}


@contextlib.contextmanager
def stage_run(
    stage: str,
    params: Mapping[str, Any],
    tracking: Mapping[str, Any],
    tags: Mapping[str, str] | None = None,
    fallback: str | None = None,
) -> Iterator[StageRun]:
    """Track the block as one MLflow run named after `stage`, with `params` as its params.

    Parameters
    ----------
    stage : str
        DVC stage name; also the run name and the ``dvc.stage`` tag.
    params : mapping
        The stage's own resolved params (what its ``dvc.yaml`` entry lists), logged flattened.
    tracking : mapping
        ``{"enabled": bool, "uri": str, "experiment": str, "unreachable": "fail" | "local"}``
        (``conf/tracking/``), with ``uri`` the store to use (:func:`store_uri`: the
        environment's ``MLFLOW_TRACKING_URI`` already applied).
    tags : mapping, optional
        Extra tags (the Hydra trial, the DVC experiment).
    fallback : str, optional
        The embedded store (:func:`local_uri`) that takes the run when the server ``uri``
        does not answer at the start (with ``unreachable = local``) or fails at the end.

    Raises
    ------
    TrackingUnreachable
        When ``uri`` is a server that does not answer within :data:`PROBE_S` and
        ``unreachable`` is not ``local``: before the block runs.

    Notes
    -----
    The run is FINISHED when the block completes, KILLED when it is interrupted (Ctrl-C,
    SIGTERM) and FAILED when it raises; its ``run_id`` is set on the yielded handle once the
    block has ended and the run was recorded.
    """
    if not tracking.get("enabled", True):
        yield StageRun(None)
        return
    uri = str(tracking["uri"])
    tags = {"dvc.stage": stage, **(tags or {})}
    problem = probe(uri)
    if problem is not None:
        if tracking.get("unreachable", "fail") != "local" or fallback is None:
            raise TrackingUnreachable(
                f"tracking server {uri} {problem}: start it, unset MLFLOW_TRACKING_URI, or "
                "pass tracking.unreachable=local to record the run locally and copy it later"
            )
        log.warning("tracking server %s %s; recording the run in %s", uri, problem, fallback)
        tags[PUSH_TAG] = uri
        uri = fallback
    opener = _Opener(uri, tracking["experiment"], stage, tags)
    opener.start()
    run = StageRun(opener, fallback)
    status = "FAILED"
    try:
        yield run
        status = "FINISHED"
    except KeyboardInterrupt:
        status = "KILLED"
        raise
    finally:
        run._close(status, _params(params))
        if run.push_to is not None and run.uri is not None:
            log.warning(
                "run %s is in %s only; copy it to the server with: %s",
                run.run_id,
                run.uri,
                push_command(run.uri, run.push_to),
            )


def push_command(source: str, target: str) -> str:
    """The shell command that copies every run of `source` waiting for `target` to it."""
    return f"python -m rsn.pipeline.tracking push --from '{source}' --to '{target}'"


def push(source: str, target: str) -> list[str]:
    """Copy every run of the store `source` tagged to be pushed to `target` (:data:`PUSH_TAG`)
    and not pushed yet: experiment, name, tags, params, metrics, artifacts, status and times.

    Returns
    -------
    list of str
        The new runs' ids on `target`. Each source run gets :data:`PUSHED_TAG`, so a second
        push copies nothing twice.
    """
    import tempfile

    import mlflow
    from mlflow.entities import Metric, Param, RunTag

    here, there = mlflow.MlflowClient(source), mlflow.MlflowClient(target)
    experiments = [experiment.experiment_id for experiment in here.search_experiments()]
    waiting = here.search_runs(
        experiments, filter_string=f"tags.`{PUSH_TAG}` = '{target}'", max_results=50000
    )
    copied = []
    for run in waiting:
        if PUSHED_TAG in run.data.tags:
            continue
        name = here.get_experiment(run.info.experiment_id).name
        found = there.get_experiment_by_name(name)
        experiment_id = found.experiment_id if found else there.create_experiment(name)
        tags = {key: value for key, value in run.data.tags.items() if key != PUSH_TAG}
        new = there.create_run(
            experiment_id,
            start_time=run.info.start_time,
            tags=tags | {"rsn.copied_from": f"{source} {run.info.run_id}"},
            run_name=run.info.run_name,
        ).info.run_id
        params = [Param(key, value) for key, value in run.data.params.items()]
        stamp = run.info.end_time or run.info.start_time
        metrics = [Metric(key, value, stamp, 0) for key, value in run.data.metrics.items()]
        for start in range(0, len(params), _MAX_PARAMS_PER_BATCH):
            there.log_batch(new, params=params[start : start + _MAX_PARAMS_PER_BATCH])
        for start in range(0, len(metrics), _MAX_METRICS_PER_BATCH):
            there.log_batch(new, metrics=metrics[start : start + _MAX_METRICS_PER_BATCH])
        if here.list_artifacts(run.info.run_id):
            with tempfile.TemporaryDirectory() as folder:
                there.log_artifacts(new, here.download_artifacts(run.info.run_id, "", folder))
        there.set_terminated(new, run.info.status, end_time=run.info.end_time)
        with _store_lock(source):
            here.log_batch(run.info.run_id, tags=[RunTag(PUSHED_TAG, new)])
        copied.append(new)
    return copied


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(prog="python -m rsn.pipeline.tracking")
    commands = parser.add_subparsers(dest="command", required=True)
    pushing = commands.add_parser("push", help="copy runs recorded locally to their server")
    pushing.add_argument("--from", dest="source", required=True, help="the embedded store")
    pushing.add_argument("--to", dest="target", required=True, help="the tracking server")
    arguments = parser.parse_args()
    ids = push(arguments.source, arguments.target)
    print(f"copied {len(ids)} run(s) to {arguments.target}")

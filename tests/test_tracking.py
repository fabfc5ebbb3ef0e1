"""Stage runs land in a real (temporary, embedded) MLflow store; a broken store costs nothing."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
from pathlib import Path

import psutil
import pytest

from rsn.pipeline.tracking import (
    flatten,
    git_commit,
    numeric_leaves,
    stage_run,
    store_root,
    store_uri,
)


def test_flatten_and_numeric_leaves() -> None:
    tree = {"a": {"b": 1, "c": [1, 2]}, "d": True, "e": float("nan"), "f": "x", "g": 2.5}
    assert flatten(tree) == {"a.b": 1, "a.c": [1, 2], "d": True, "e": tree["e"], "f": "x", "g": 2.5}
    assert numeric_leaves(tree) == {"a.b": 1.0, "g": 2.5}


def test_a_stage_run_records_params_metrics_tags_and_artifacts(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    monkeypatch.chdir(tmp_path)
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    figure = tmp_path / "figure.txt"
    figure.write_text("plot")
    tracking = {"enabled": True, "uri": uri, "experiment": "test"}
    with stage_run("augment", {"augment": {"k": 10}}, tracking) as run:
        run.log_metrics({"score": {"f1": 0.9}, "label": "not a number"})
        run.log_artifact(figure)
    import mlflow

    client = mlflow.MlflowClient(uri)
    stored = client.get_run(run.run_id)
    assert stored.info.run_name == "augment" and stored.info.status == "FINISHED"
    assert stored.data.tags["dvc.stage"] == "augment" and "git.commit" in stored.data.tags
    assert stored.data.params == {"augment.k": "10"}
    assert stored.data.metrics == {"score.f1": 0.9}
    assert [a.path for a in client.list_artifacts(run.run_id)] == ["figure.txt"]


def test_an_unusable_store_never_fails_the_stage() -> None:
    tracking = {"enabled": True, "uri": "sqlite:////proc/no/such/dir/mlflow.db", "experiment": "e"}
    ran = False
    with stage_run("x", {}, tracking) as run:
        run.log_metrics({"a": 1})
        ran = True
    assert ran and run.run_id is None


def test_a_failing_stage_is_recorded_failed_with_all_its_params(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    config = {"group": {f"key{i:03d}": i for i in range(250)}}
    with (
        pytest.raises(RuntimeError),
        stage_run("grasp", config, {"enabled": True, "uri": uri, "experiment": "t"}) as run,
    ):
        raise RuntimeError("stage failed")
    import mlflow

    stored = mlflow.MlflowClient(uri).get_run(run.run_id)
    assert stored.info.status == "FAILED"
    assert len(stored.data.params) == 250 and stored.data.params["group.key249"] == "249"


def test_a_relative_store_is_anchored_at_the_main_checkout(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("DVC_ROOT", raising=False)
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    temp_workspace = tmp_path / "repo/.dvc/tmp/exps/run/a1b2c3"
    assert store_root(temp_workspace) == tmp_path / "repo"
    assert store_root(tmp_path / "repo") == tmp_path / "repo"
    monkeypatch.setenv("DVC_ROOT", str(tmp_path / "main"))
    assert store_root(temp_workspace) == tmp_path / "main"
    tracking = {"uri": "sqlite:///mlflow.db"}
    assert store_uri(tracking, tmp_path) == f"sqlite:///{tmp_path}/mlflow.db"
    assert store_uri({"uri": "sqlite:////abs/m.db"}, tmp_path) == "sqlite:////abs/m.db"
    monkeypatch.setenv("MLFLOW_TRACKING_URI", "http://server:5000")
    assert store_uri(tracking, tmp_path) == "http://server:5000"


_JOB = """
import sys
from rsn.pipeline.tracking import stage_run
tracking = {"enabled": True, "uri": sys.argv[1], "experiment": "sweep"}
with stage_run("job", {"trial": int(sys.argv[2])}, tracking) as run:
    run.log_metrics({"score": int(sys.argv[2])})
print(run.run_id)
"""


def test_four_jobs_starting_on_a_new_store_are_all_recorded(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    uri = f"sqlite:///{tmp_path / 'new.db'}"
    jobs = [
        subprocess.Popen(
            [sys.executable, "-c", _JOB, uri, str(trial)], stdout=subprocess.PIPE, text=True
        )
        for trial in range(4)
    ]
    ids = [job.communicate(timeout=300)[0].strip() for job in jobs]
    assert all(ids) and len(set(ids)) == 4
    import mlflow

    client = mlflow.MlflowClient(uri)
    runs = client.search_runs([client.get_experiment_by_name("sweep").experiment_id])
    assert sorted(run.data.params["trial"] for run in runs) == ["0", "1", "2", "3"]
    assert {run.info.status for run in runs} == {"FINISHED"}


def test_artifacts_live_beside_the_store_not_in_the_working_directory(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    store = tmp_path / "store"
    store.mkdir()
    figure = tmp_path / "figure.txt"
    figure.write_text("plot")
    uri = f"sqlite:///{store / 'mlflow.db'}"
    with stage_run("s", {}, {"enabled": True, "uri": uri, "experiment": "e"}) as run:
        run.log_artifact(figure)
    assert list(elsewhere.iterdir()) == []
    assert [p.name for p in (store / "mlartifacts/e").rglob("figure.txt")] == ["figure.txt"]


def test_an_interrupted_stage_is_killed_and_a_dead_ones_run_is_closed_on_the_next_start(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.delenv("MLFLOW_TRACKING_URI", raising=False)
    uri = f"sqlite:///{tmp_path / 'mlflow.db'}"
    tracking = {"enabled": True, "uri": uri, "experiment": "k"}
    with pytest.raises(KeyboardInterrupt), stage_run("ctrl_c", {}, tracking) as interrupted:
        raise KeyboardInterrupt
    import mlflow

    client = mlflow.MlflowClient(uri)
    assert client.get_run(interrupted.run_id).info.status == "KILLED"

    # A stage killed by SIGKILL leaves its run RUNNING, with its (now dead) process in its tags.
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    experiment = client.get_experiment_by_name("k").experiment_id
    orphan = client.create_run(
        experiment,
        run_name="killed",
        tags={"rsn.host": socket.gethostname(), "rsn.pid": str(dead.pid), "rsn.pid_started": "1.0"},
    ).info.run_id
    alive = client.create_run(
        experiment,
        run_name="alive",
        tags={
            "rsn.host": socket.gethostname(),
            "rsn.pid": str(os.getpid()),
            "rsn.pid_started": repr(psutil.Process().create_time()),
        },
    ).info.run_id
    with stage_run("next", {}, tracking):
        pass
    assert client.get_run(orphan).info.status == "KILLED"
    assert client.get_run(alive).info.status == "RUNNING"


def test_a_dvc_experiments_runs_carry_its_baseline_commit_not_dirty(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A queued experiment's tree holds its own changes; DVC names the commit it builds on."""
    monkeypatch.setenv("DVC_EXP_BASELINE_REV", "0123abcd" * 5)
    assert git_commit() == "0123abcd" * 5

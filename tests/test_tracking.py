"""Stage runs land in a real (temporary, embedded) MLflow store; a broken store costs nothing."""

from __future__ import annotations

from pathlib import Path

import pytest

from rsn.tracking import flatten, numeric_leaves, stage_run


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


def test_an_unusable_store_never_fails_the_stage(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("MLFLOW_TRACKING_URI", "sqlite:////proc/no/such/dir/mlflow.db")
    ran = False
    with stage_run("x", {}, {"enabled": True, "uri": "unused", "experiment": "e"}) as run:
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

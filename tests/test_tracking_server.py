"""No run is lost silently: a relative store anywhere, and a real ``mlflow server`` on
127.0.0.1, up, stopped before the run, and killed during it."""

from __future__ import annotations

import logging
import os
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest
import yaml

from rsn.pipeline.cli import execute
from rsn.pipeline.stagespec import StageSpec
from rsn.pipeline.tracking import TrackingUnreachable, push, stage_run

REPO = Path(__file__).resolve().parents[1]


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def _toy_spec(tmp_path: Path) -> StageSpec:
    dvc_yaml = tmp_path / "dvc.yaml"
    dvc_yaml.write_text(yaml.safe_dump({"stages": {"toy": {"cmd": "x", "params": ["seed"]}}}))
    return StageSpec.load("toy", dvc_yaml)


def test_a_relative_sqlite_uri_is_anchored_at_the_repository_wherever_the_stage_runs(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, compose_config
) -> None:
    monkeypatch.delenv("DVC_ROOT", raising=False)
    monkeypatch.setenv("MLFLOW_TRACKING_URI", "sqlite:///rel.db")
    workspace, elsewhere = tmp_path / "repo", tmp_path / "repo/stages"
    elsewhere.mkdir(parents=True)
    monkeypatch.chdir(elsewhere)
    execute(
        _toy_spec(tmp_path),
        lambda cfg: {"metrics": {"x": 1}},
        compose_config(),
        workspace=workspace,
    )
    assert list(elsewhere.iterdir()) == []
    import mlflow

    client = mlflow.MlflowClient(f"sqlite:///{workspace / 'rel.db'}")
    runs = client.search_runs([client.get_experiment_by_name("rsn").experiment_id])
    assert [run.data.metrics["x"] for run in runs] == [1.0]


def test_a_closed_port_stops_the_stage_in_seconds_before_its_work(tmp_path: Path) -> None:
    tracking = {"enabled": True, "uri": f"http://127.0.0.1:{_free_port()}", "experiment": "e"}
    start = time.perf_counter()
    with (
        pytest.raises(TrackingUnreachable, match="tracking.unreachable=local"),
        stage_run("s", {}, tracking, fallback=f"sqlite:///{tmp_path / 'm.db'}"),
    ):
        pytest.fail("the stage's work started")
    assert time.perf_counter() - start < 10


def test_the_dvc_entry_exits_1_with_one_line_on_an_unreachable_server(tmp_path: Path) -> None:
    (tmp_path / "params.yaml").write_text((REPO / "params.yaml").read_text())
    env = {**os.environ, "MLFLOW_TRACKING_URI": f"http://127.0.0.1:{_free_port()}"}
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, str(REPO / "stages/check_params.py"), "--params", "params.yaml"],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 1
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("check_params: error: tracking server http://127.0.0.1:"), last
    assert not (tmp_path / "reports").exists()
    assert time.perf_counter() - start < 30  # Python and the imports included


class _Server:
    """``mlflow server`` on 127.0.0.1 with its own store, started and stopped by the test."""

    def __init__(self, folder: Path) -> None:
        self.folder, self.port = folder, _free_port()
        self.uri = f"http://127.0.0.1:{self.port}"
        self.process: subprocess.Popen | None = None

    def start(self) -> None:
        self.process = subprocess.Popen(
            [
                str(Path(sys.executable).parent / "mlflow"),
                "server",
                "--host",
                "127.0.0.1",
                "--port",
                str(self.port),
                "--workers",
                "1",
                "--backend-store-uri",
                f"sqlite:///{self.folder / 'server.db'}",
                "--artifacts-destination",
                str(self.folder / "artifacts"),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            try:
                urllib.request.urlopen(f"{self.uri}/health", timeout=2).close()
                return
            except OSError:
                time.sleep(0.5)
        raise RuntimeError("mlflow server did not start")

    def stop(self) -> None:
        if self.process is not None and self.process.poll() is None:
            os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()
        self.process = None


@pytest.fixture
def server(tmp_path: Path):
    running = _Server(tmp_path / "server")
    running.folder.mkdir()
    running.start()
    yield running
    running.stop()


def _server_runs(uri: str) -> list:
    import mlflow

    client = mlflow.MlflowClient(uri)
    experiment = client.get_experiment_by_name("e")
    return client.search_runs([experiment.experiment_id]) if experiment else []


@pytest.mark.slow
def test_a_run_reaches_a_live_server(server: _Server, tmp_path: Path) -> None:
    tracking = {"enabled": True, "uri": server.uri, "experiment": "e"}
    with stage_run("up", {"k": 1}, tracking, fallback=f"sqlite:///{tmp_path / 'm.db'}") as run:
        run.log_metrics({"score": 0.5})
    assert run.uri == server.uri and run.push_to is None
    (stored,) = _server_runs(server.uri)
    assert stored.data.metrics == {"score": 0.5} and stored.info.status == "FINISHED"


@pytest.mark.slow
def test_a_server_stopped_before_the_run_fails_fast_or_records_locally(
    server: _Server, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    server.stop()
    local = f"sqlite:///{tmp_path / 'local.db'}"
    tracking = {"enabled": True, "uri": server.uri, "experiment": "e"}
    start = time.perf_counter()
    with pytest.raises(TrackingUnreachable), stage_run("down", {}, tracking, fallback=local):
        pytest.fail("the stage's work started")
    assert time.perf_counter() - start < 10
    with (
        caplog.at_level(logging.WARNING),
        stage_run("down", {"k": 2}, tracking | {"unreachable": "local"}, fallback=local) as run,
    ):
        run.log_metrics({"score": 0.7})
    assert run.uri == local and run.push_to == server.uri
    assert (
        f"python -m rsn.pipeline.tracking push --from '{local}' --to '{server.uri}'" in caplog.text
    )
    server.start()
    assert len(push(local, server.uri)) == 1
    assert push(local, server.uri) == []  # a second push copies nothing twice
    (stored,) = _server_runs(server.uri)
    assert stored.data.metrics == {"score": 0.7} and stored.data.params == {"k": "2"}


@pytest.mark.slow
def test_a_server_killed_during_the_run_costs_neither_the_stage_nor_the_run(
    server: _Server, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    local = f"sqlite:///{tmp_path / 'local.db'}"
    tracking = {"enabled": True, "uri": server.uri, "experiment": "e"}
    figure = tmp_path / "figure.txt"
    figure.write_text("plot")
    with (
        caplog.at_level(logging.WARNING),
        stage_run("killed", {"k": 3}, tracking, fallback=local) as run,
    ):
        time.sleep(3)  # the run is created on the server in the background meanwhile
        server.stop()
        run.log_metrics({"score": 0.9})
        run.log_artifact(figure)
        start = time.perf_counter()
    assert time.perf_counter() - start < 60
    assert run.uri == local and run.push_to == server.uri
    assert "python -m rsn.pipeline.tracking push" in caplog.text
    server.start()
    (copied,) = push(local, server.uri)
    import mlflow

    stored = mlflow.MlflowClient(server.uri).get_run(copied)
    assert stored.data.metrics == {"score": 0.9} and stored.info.status == "FINISHED"
    assert [a.path for a in mlflow.MlflowClient(server.uri).list_artifacts(copied)] == [
        "figure.txt"
    ]

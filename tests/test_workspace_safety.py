"""The one rule, end to end: a Hydra multirun of every stage leaves the DVC workspace as it was.

In a temporary copy of the repository the smoke pipeline is reproduced with ``dvc repro``; then
every stage of ``dvc.yaml`` is run as a two-job Hydra multirun (``-m jobs=1,2``: two concurrent
jobs, the joblib launcher, differing in the worker count only) on the smoke profile. Afterwards
``dvc status`` still reports nothing to do, every file git or DVC tracks has the same bytes,
every job wrote its stage's outputs under its own job folder, the two jobs' JSON outputs are
identical (the worker count changes how fast, never what), and every job is a FINISHED MLflow
run in the copy's one store, with its own stage's params only.

(The swept key must leave the workspace's inputs valid: ``seed=1,2`` would make
``segment_report`` refuse the workspace's segmentation, computed with the configured seed.)

Each stage runs under its config view here, so this test is also the real check that no stage
reads a key its ``dvc.yaml`` entry does not list. Slow (a smoke ``dvc repro`` and 15 sweeps):
``make test-all`` and ``.ci/run`` run it.
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from rsn.dataset.archive import MIRROR_ENV
from rsn.pipeline.stagespec import StageSpec

pytestmark = pytest.mark.slow
REPO = Path(__file__).resolve().parents[1]
WORKERS = ("1", "2")


def _sh(args: list[str], cwd: Path, env: dict[str, str], timeout: int = 1800) -> str:
    done = subprocess.run(
        args, cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout, check=False
    )
    assert done.returncode == 0, (
        f"{' '.join(args)} failed:\n{done.stdout[-3000:]}\n{done.stderr[-6000:]}"
    )
    return done.stdout


def _tracked_digests(root: Path) -> dict[str, str]:
    """sha256 of every file git tracks and every file below data/ and reports/ (DVC's outs)."""
    listed = subprocess.run(
        ["git", "ls-files", "-z"], cwd=root, capture_output=True, check=True
    ).stdout.split(b"\0")
    files = {root / name.decode() for name in listed if name}
    for folder in ("data", "reports"):
        files |= {path for path in (root / folder).rglob("*") if path.is_file()}
    return {
        str(path.relative_to(root)): hashlib.sha256(path.read_bytes()).hexdigest()
        for path in sorted(files)
        if path.is_file()
    }


@pytest.fixture(scope="module")
def smoke_workspace(
    tmp_path_factory: pytest.TempPathFactory, mirror_zip: Path
) -> tuple[Path, dict[str, str]]:
    work = tmp_path_factory.mktemp("workspace")
    files = subprocess.run(
        ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
        cwd=REPO,
        capture_output=True,
        check=True,
    ).stdout
    pack = subprocess.run(
        ["tar", "--null", "-T", "-", "-cf", "-"], cwd=REPO, input=files, capture_output=True
    )
    subprocess.run(["tar", "-xf", "-", "-C", str(work)], input=pack.stdout, check=True)
    env = {
        **os.environ,
        "PYTHONPATH": str(work / "src"),
        "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}",
        MIRROR_ENV: str(mirror_zip),
    }
    env.pop("MLFLOW_TRACKING_URI", None)
    env.pop("DVC_ROOT", None)
    git = ["git", "-c", "user.name=test", "-c", "user.email=test@localhost"]
    _sh(["git", "init", "-q"], work, env)
    (work / "dvc.lock").unlink(missing_ok=True)
    _sh([sys.executable, "-m", "rsn.pipeline.config", "profile=smoke"], work, env)
    _sh(["git", "add", "-A"], work, env)
    _sh([*git, "commit", "-qm", "smoke"], work, env)
    _sh(["dvc", "repro", "--quiet"], work, env, timeout=3600)
    # Committed, as a user's repository is: an experiment starts from the commit's dvc.lock.
    _sh(["git", "add", "-A"], work, env)
    _sh([*git, "commit", "-qm", "smoke repro"], work, env)
    return work, env


def test_a_multirun_of_every_stage_leaves_the_workspace_unchanged(smoke_workspace) -> None:
    work, env = smoke_workspace
    _sh(["dvc", "status", "--quiet"], work, env)  # exits 1 when anything changed
    before = _tracked_digests(work)
    stages = list(yaml.safe_load((work / "dvc.yaml").read_text())["stages"])
    params = yaml.safe_load((work / "params.yaml").read_text())
    differing: list[str] = []  # JSON outputs that differ between jobs=1 and jobs=2
    for stage in stages:
        sweep = work / "multirun" / stage
        _sh(
            [
                sys.executable,
                f"stages/{stage}.py",
                "-m",
                "profile=smoke",
                f"jobs={','.join(WORKERS)}",
                f"hydra.sweep.dir={sweep}",
            ],
            work,
            env,
        )
        spec = StageSpec.load(stage, work / "dvc.yaml")
        for job in range(len(WORKERS)):
            for out in spec.expand(spec.outs, params["paths"]):
                assert (sweep / str(job) / out).exists(), f"{stage} job {job}: {out} missing"
        for out in spec.expand(spec.outs, params["paths"]):
            first, second = sweep / "0" / out, sweep / "1" / out
            for path in [first] if first.is_file() else sorted(first.rglob("*.json")):
                other = second / path.relative_to(first) if path != first else second
                if path.suffix == ".json" and path.read_bytes() != other.read_bytes():
                    differing.append(f"{stage}: {path.relative_to(sweep / '0')}")

    assert _tracked_digests(work) == before
    status = subprocess.run(
        ["dvc", "status", "--quiet"], cwd=work, env=env, capture_output=True, text=True
    )
    assert status.returncode == 0, status.stdout

    import mlflow

    client = mlflow.MlflowClient(f"sqlite:///{work / 'mlflow.db'}")
    experiment = client.get_experiment_by_name(params["tracking"]["experiment"])
    runs = client.search_runs([experiment.experiment_id], max_results=10000)
    for stage in stages:
        swept = [
            run for run in runs if run.info.run_name == stage and "rsn.sweep_dir" in run.data.tags
        ]
        assert len(swept) == len(WORKERS), f"{stage}: {len(swept)} multirun runs recorded"
        assert {run.info.status for run in swept} == {"FINISHED"}
        spec = StageSpec.load(stage, work / "dvc.yaml")
        # check_params hashes the whole params.yaml: its run logs every section.
        listed = set(params) if spec.all_params else {key.split(".")[0] for key in spec.params}
        for run in swept:
            assert {key.split(".")[0] for key in run.data.params} <= listed, stage
    # Last, so that every other check has run: a wall-clock number in an output shows up here.
    assert differing == [], f"outputs that depend on the worker count: {differing}"


def test_the_worker_count_is_no_hashed_param(smoke_workspace) -> None:
    """Only check_params (which hashes the whole file, to check every edit) sees ``jobs=1``;
    its token is the same for every valid configuration, so no other stage would rerun."""
    work, env = smoke_workspace
    params = (work / "params.yaml").read_text()
    try:
        (work / "params.yaml").write_text(params.replace("\njobs: 2\n", "\njobs: 1\n"))
        assert "\njobs: 1\n" in (work / "params.yaml").read_text()
        status = subprocess.run(
            ["dvc", "status", "--json"], cwd=work, env=env, capture_output=True, text=True
        )
        assert list(json.loads(status.stdout)) == ["check_params"], status.stdout
    finally:
        (work / "params.yaml").write_text(params)


def test_a_queued_experiments_runs_land_in_the_main_checkouts_store(smoke_workspace) -> None:
    """``dvc exp run`` in a temporary workspace (.dvc/tmp/exps/...), as ``--queue`` runs it."""
    work, env = smoke_workspace
    # -S composes conf/ (profile full by default): name the profile the workspace was built with.
    overrides = ["-S", "profile=smoke", "-S", "dataset.timeout_s=4"]
    _sh(["dvc", "exp", "run", "--temp", "-n", "timeout4", *overrides], work, env)
    import mlflow

    client = mlflow.MlflowClient(f"sqlite:///{work / 'mlflow.db'}")
    experiment = client.get_experiment_by_name("rsn")
    runs = client.search_runs(
        [experiment.experiment_id], filter_string="tags.`dvc.exp_name` = 'timeout4'"
    )
    # check_params first (the params changed), then the one stage that reads the changed key.
    assert sorted(run.info.run_name for run in runs) == ["check_params", "download"]
    assert runs[0].info.status == "FINISHED"
    params = runs[0].data.params
    assert params["dataset.timeout_s"] == "4" and all(k.startswith("dataset.") for k in params)
    assert not list((work / ".dvc/tmp").glob("exps/**/mlflow.db"))
    # The README's view of the experiments fits a terminal: the changed params and headline
    # metrics, without the deps' hashes (every column named by a path).
    shown = subprocess.run(
        ["dvc", "exp", "show", "--md", "--only-changed", "--drop", ".*/.*"],
        cwd=work,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "dataset.timeout_s" in shown.splitlines()[0], shown
    assert max(len(line) for line in shown.splitlines()) <= 200, shown

"""A bad parameter or a bad robot log never costs an output, through real ``dvc repro``.

The workspace is a copy of the repository whose every stage output is a stand-in file recorded
with ``dvc commit`` (only ``check_params`` runs for real, so that its token is the real one):
building it takes seconds, and DVC treats it as it treats real outputs, removing a stage's outs
before it runs the stage. Each mutation of ``params.yaml`` must then stop ``dvc repro`` with one
line naming the key, and leave every output and report byte-identical.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from digests import output_digests
from test_schema import _mutations

pytestmark = pytest.mark.slow
REPO = Path(__file__).resolve().parents[1]
DVC_FUZZ_COUNT = 12


def _sh(args: list[str], cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)


@pytest.fixture(scope="module")
def committed_workspace(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, str]]:
    work = tmp_path_factory.mktemp("dvc")
    files = _sh(["git", "ls-files", "-z"], REPO, dict(os.environ)).stdout
    pack = subprocess.run(
        ["tar", "--null", "-T", "-", "-cf", "-"],
        cwd=REPO,
        input=files.encode(),
        capture_output=True,
    )
    subprocess.run(["tar", "-xf", "-", "-C", str(work)], input=pack.stdout, check=True)
    env = {
        **os.environ,
        "PYTHONPATH": str(work / "src"),
        "PATH": f"{Path(sys.executable).parent}:{os.environ['PATH']}",
        "MLFLOW_TRACKING_URI": f"sqlite:///{work / 'mlflow.db'}",
    }
    env.pop("DVC_ROOT", None)
    (work / "dvc.lock").unlink()
    params = yaml.safe_load((work / "params.yaml").read_text())
    stages = yaml.safe_load((work / "dvc.yaml").read_text())["stages"]

    def resolve(template: str) -> Path:
        text = re.sub(r"\$\{paths\.(\w+)\}", lambda m: str(params["paths"][m.group(1)]), template)
        return work / text.replace("${grasp.logs}", params["grasp"]["logs"])

    git = ["git", "-c", "user.name=t", "-c", "user.email=t@localhost"]
    for step in (["git", "init", "-q"], ["git", "add", "-A"], [*git, "commit", "-qm", "ws"]):
        assert _sh(step, work, env).returncode == 0
    done = _sh(["dvc", "repro", "-q", "check_params"], work, env)
    assert done.returncode == 0, done.stderr
    for name, stage in stages.items():
        for entry in stage.get("outs", []):
            out = resolve(next(iter(entry)) if isinstance(entry, dict) else entry)
            if name == "check_params":
                continue
            target = out if out.suffix else out / "stand-in.txt"
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(f"{name}: {out.name}\n")
    done = _sh(["dvc", "commit", "-f", "-q"], work, env)
    assert done.returncode == 0, done.stderr
    assert _sh(["dvc", "status", "-q"], work, env).returncode == 0
    return work, env


def _repro_fails(work: Path, env: dict[str, str], *args: str) -> str:
    before = output_digests(work)
    done = _sh(["dvc", *(args or ("repro",))], work, env)
    assert done.returncode != 0, done.stdout[-2000:]
    assert output_digests(work) == before, "an output or report changed"
    return next(line for line in done.stderr.splitlines() if ": error: " in line)


def test_random_mutations_stop_dvc_repro_before_any_output_is_removed(committed_workspace) -> None:
    work, env = committed_workspace
    good = (work / "params.yaml").read_text()
    try:
        for kind, key, mutated in _mutations(yaml.safe_load(good), DVC_FUZZ_COUNT, seed=2024):
            (work / "params.yaml").write_text(yaml.safe_dump(mutated, sort_keys=False))
            line = _repro_fails(work, env)
            assert line.startswith(f"check_params: error: params.yaml: {key}"), (kind, line)
    finally:
        (work / "params.yaml").write_text(good)


def test_the_issues_params_cases_through_dvc(committed_workspace) -> None:
    work, env = committed_workspace
    good = (work / "params.yaml").read_text()
    misspelt = good.replace("\n  folds: 10\n", "\n  folds: 10\n  fodls: 5\n", 1)
    renamed = good.replace("\n  folds: 10\n", "\n  fodls: 10\n", 1)
    try:
        for text, expected in ((misspelt, "segmentation.fodls=5"), (renamed, "segmentation.folds")):
            assert text != good
            (work / "params.yaml").write_text(text)
            assert expected in _repro_fails(work, env)
        (work / "params.yaml").write_text(good)
        line = _repro_fails(work, env, "exp", "run", "-S", "segmentation.folds=1")
        assert line.endswith("segmentation.folds=1: must be an integer >= 2")
    finally:
        (work / "params.yaml").write_text(good)


def test_a_bad_robot_log_stops_before_grasp_analyse(committed_workspace, tmp_path: Path) -> None:
    work, env = committed_workspace
    good = (work / "params.yaml").read_text()
    logs = tmp_path / "robot"
    logs.mkdir()
    (logs / "paper_rg_scalpel_000.csv").write_text("trial,protocol\npaper_rg_scalpel_000,rg\n")
    source = good.replace("  source: sim\n", "  source: logs\n").replace(
        "  logs: logs/grasp\n", f"  logs: {logs}\n"
    )
    try:
        (work / "params.yaml").write_text(source)
        line = _repro_fails(work, env)
        assert line.startswith(f"grasp_check_logs: error: {logs}/paper_rg_scalpel_000.csv:")
    finally:
        (work / "params.yaml").write_text(good)

"""Stage scripts run the DVC way (--params, writing the workspace) and the Hydra way (writing
only under the job folder), and fail with one clean line either way."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
import yaml

from rsn.dataset.archive import safe_extract
from rsn.dataset.manifest import write_manifest
from rsn.pipeline.cli import params_config

REPO = Path(__file__).resolve().parents[1]


def _tiny_dataset(tmp_path: Path) -> tuple[Path, Path]:
    archive = tmp_path / "ds.zip"
    with zipfile.ZipFile(archive, "w") as zf:
        zf.writestr("top/LICENSE", "GPL")
    unpacked = tmp_path / "unpacked"
    unpacked.mkdir()
    safe_extract(archive, unpacked)
    manifest = tmp_path / "manifest.sha256"
    write_manifest(unpacked, manifest)
    return archive, manifest


def _run(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(REPO / "stages/download.py"), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )


def _params_file(tmp_path: Path, archive: Path, manifest: Path) -> Path:
    params = yaml.safe_load((REPO / "params.yaml").read_text())
    params["paths"] |= {"raw": "raw", "manifest": str(manifest), "dataset_mirror": None}
    params["dataset"]["sources"] = [str(archive)]
    params["tracking"]["enabled"] = False
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump(params))
    return path


def test_params_mode_reads_the_file_and_applies_overrides(tmp_path: Path) -> None:
    archive, manifest = _tiny_dataset(tmp_path)
    _params_file(tmp_path, archive, manifest)
    done = _run(["--params", "params.yaml"], tmp_path)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "raw/LICENSE").read_text() == "GPL"

    failed = _run(
        ["--params", "params.yaml", f"dataset.sources=[{tmp_path / 'none.zip'}]"], tmp_path
    )
    assert failed.returncode != 0
    last = failed.stderr.strip().splitlines()[-1]
    assert last.startswith("download: error: no dataset source could be read")
    assert "Traceback" not in failed.stderr
    assert (tmp_path / "raw/LICENSE").read_text() == "GPL"


@pytest.mark.parametrize(
    "override, message",
    [
        ("datset.timeout_s=3", "Could not override 'datset.timeout_s'"),
        ("dataset.timeout=3", "Could not override 'dataset.timeout'"),
        ("dataset.timeout_s=1,2", "a sweep needs Hydra mode"),
        ("profile=smoke", "chooses a config group"),
        ("dataset.timeout_s=[1", "no viable alternative"),
    ],
)
def test_params_mode_validates_overrides_as_hydra_does(override: str, message: str) -> None:
    with pytest.raises(ValueError, match=message) as error:
        params_config([str(REPO / "params.yaml"), override])
    assert "\n" not in str(error.value)


def test_params_mode_parses_values_and_adds_keys_as_hydra_does() -> None:
    config = params_config(
        [str(REPO / "params.yaml"), "dataset.timeout_s=2.5", "+extra.key=[1,2]", "~dataset.commit"]
    )
    assert config.dataset.timeout_s == 2.5 and list(config.extra.key) == [1, 2]
    assert "commit" not in config.dataset


def test_hydra_mode_reads_the_workspace_and_writes_only_the_job_folder(tmp_path: Path) -> None:
    archive, manifest = _tiny_dataset(tmp_path)
    raw = REPO / "data/raw"
    before = raw.stat().st_mtime_ns if raw.exists() else None
    done = _run(
        [
            f"paths.manifest={manifest}",
            f"dataset.sources=[{archive}]",
            "paths.dataset_mirror=null",
            "tracking.enabled=false",
            f"hydra.run.dir={tmp_path / 'job'}",
        ],
        tmp_path,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "job/data/raw/LICENSE").read_text() == "GPL"
    assert (tmp_path / "job/.hydra/overrides.yaml").is_file()
    assert (tmp_path / "job/download.log").is_file()
    assert (raw.stat().st_mtime_ns if raw.exists() else None) == before


def test_hydra_mode_prints_one_line_for_bad_input(tmp_path: Path) -> None:
    done = _run(
        [
            f"dataset.sources=[{tmp_path / 'none.zip'}]",
            "paths.dataset_mirror=null",
            "tracking.enabled=false",
            f"hydra.run.dir={tmp_path / 'job'}",
        ],
        tmp_path,
    )
    assert done.returncode == 1
    assert done.stderr.strip().startswith("download: error: no dataset source could be read")
    assert len(done.stderr.strip().splitlines()) == 1, done.stderr


def test_a_sweeps_bad_job_names_its_trial_in_one_line(tmp_path: Path) -> None:
    done = _run(
        [
            "-m",
            f"dataset.sources=[{tmp_path / 'a.zip'}],[{tmp_path / 'b.zip'}]",
            "paths.dataset_mirror=null",
            "tracking.enabled=false",
            "hydra/launcher=basic",
            f"hydra.sweep.dir={tmp_path / 'sweep'}",
        ],
        tmp_path,
    )
    assert done.returncode == 1 and "Traceback" not in done.stderr
    lines = done.stderr.strip().splitlines()
    assert lines[0].startswith("Error executing job with overrides: ['dataset.sources=")
    assert lines[1].startswith("download: error: no dataset source could be read")


def test_hydra_mode_refuses_to_write_the_workspace(tmp_path: Path) -> None:
    done = _run(
        [
            f"paths.raw={REPO / 'data/raw'}",
            "tracking.enabled=false",
            f"hydra.run.dir={tmp_path / 'job'}",
        ],
        tmp_path,
    )
    assert done.returncode == 1 and "Traceback" not in done.stderr
    assert "is an output of stage download inside the DVC workspace" in done.stderr

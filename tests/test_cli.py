"""Stage scripts run the DVC way (--params) and the Hydra way, and fail with one clean line."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import yaml

from rsn.dataset import safe_extract, write_manifest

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


def test_params_mode_reads_the_file_and_applies_overrides(tmp_path: Path) -> None:
    archive, manifest = _tiny_dataset(tmp_path)
    params = yaml.safe_load((REPO / "params.yaml").read_text())
    params["paths"] |= {"raw": str(tmp_path / "raw"), "manifest": str(manifest)}
    params["dataset"]["sources"] = [str(archive)]
    params["tracking"]["enabled"] = False
    (tmp_path / "params.yaml").write_text(yaml.safe_dump(params))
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


def test_hydra_mode_composes_conf_with_overrides(tmp_path: Path) -> None:
    archive, manifest = _tiny_dataset(tmp_path)
    done = _run(
        [
            f"paths.raw={tmp_path / 'raw'}",
            f"paths.manifest={manifest}",
            f"dataset.sources=[{archive}]",
            "tracking.enabled=false",
            f"hydra.run.dir={tmp_path / 'hydra'}",
        ],
        tmp_path,
    )
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "raw/LICENSE").is_file()
    assert (tmp_path / "hydra/.hydra/overrides.yaml").is_file()

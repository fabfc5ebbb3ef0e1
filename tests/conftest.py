"""Shared fixtures: the real dataset, unpacked once per test session from the offline mirror."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from rsn.dataset import MIRROR_ENV, safe_extract

REPO = Path(__file__).resolve().parents[1]
MIRROR = Path(
    os.environ.get(
        MIRROR_ENV, REPO.parent / "shared/datasets/Surgical-Instrument-Dataset-master.zip"
    )
)


@pytest.fixture(scope="session")
def mirror_zip() -> Path:
    """The offline mirror of the authors' archive (``$RSN_DATASET_MIRROR`` or ``../shared``)."""
    if not MIRROR.is_file():
        pytest.fail(f"{MIRROR}: dataset mirror missing; set {MIRROR_ENV} to its path")
    return MIRROR


@pytest.fixture(scope="session")
def raw_root(tmp_path_factory: pytest.TempPathFactory, mirror_zip: Path) -> Path:
    """The unpacked dataset (what stage ``download`` leaves in ``data/raw``)."""
    root = tmp_path_factory.mktemp("raw")
    safe_extract(mirror_zip, root)
    return root

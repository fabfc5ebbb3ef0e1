"""Shared fixtures: the real dataset (unpacked once per session from the offline mirror), the
composed configuration, and a stage's own view of it."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig, OmegaConf

from rsn.dataset.archive import MIRROR_ENV, safe_extract
from rsn.pipeline.config import CONF_DIR
from rsn.pipeline.stagespec import StageSpec, place_paths, stage_view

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


@pytest.fixture
def compose_config():
    """``compose_config(*overrides)``: ``conf/`` composed as Hydra does, with the overrides.

    The one place tests compose the configuration; a test that needs its outputs out of the
    workspace passes ``paths.data=...`` and ``paths.reports=...`` (see :func:`smoke_config`).
    """

    def _compose(*overrides: str) -> DictConfig:
        with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
            return compose(config_name="config", overrides=list(overrides))

    return _compose


@pytest.fixture
def smoke_config(compose_config, tmp_path: Path):
    """``smoke_config(*overrides)``: smoke profile, tracking off, every output under tmp_path."""

    def _compose(*overrides: str) -> DictConfig:
        return compose_config(
            "profile=smoke",
            "tracking.enabled=false",
            f"paths.data={tmp_path / 'data'}",
            f"paths.reports={tmp_path / 'reports'}",
            *overrides,
        )

    return _compose


@pytest.fixture
def stage_config(smoke_config):
    """``stage_config(stage, *overrides)``: what the wrapper hands stage `stage` under Hydra.

    The smoke composition (:func:`smoke_config`: every data and report path under `tmp_path`)
    cut to the keys the stage's ``dvc.yaml`` ``params:`` list names (plus ``paths``,
    ``tracking``, ``jobs``), read-only: a stage run on it fails on any read of a key DVC does
    not hash for it, as it does under the wrapper.
    """

    def _view(stage: str, *overrides: str) -> DictConfig:
        spec = StageSpec.load(stage)
        resolved = OmegaConf.to_container(smoke_config(*overrides), resolve=True)
        paths = place_paths(resolved["paths"], spec, workspace=REPO, job_dir=None)
        return stage_view(resolved, spec, paths)

    return _view

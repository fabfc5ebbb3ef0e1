"""Fixtures of the grasp tests: the composed smoke config and a real pile from the dataset."""

from __future__ import annotations

import json
from pathlib import Path

import cv2
import numpy as np
import pytest
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from rsn.augment.labelme import rasterise, read_annotation
from rsn.grasp.control.motions import Gains
from rsn.grasp.control.sensor_calibration import calibrate, sensor_gains
from rsn.grasp.sim.world import RigParams
from rsn.pipeline.config import CONF_DIR


@pytest.fixture
def grasp_config(tmp_path: Path):
    """The smoke-profile config with every grasp path under `tmp_path`, tracking off."""
    overrides = [
        "profile=smoke",
        "tracking.enabled=false",
        f"paths.data={tmp_path / 'data'}",
        f"paths.reports={tmp_path / 'reports'}",
    ]
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        return compose(config_name="config", overrides=overrides)


# A kinect camera for tests that look without running grasp_depth_model: the stage's fit on
# the dataset, rounded (any valid parameters would do; these keep the tests' scenes realistic).
KINECT = {
    "steel_gain": 1.0,
    "steel_bias_mm": -3.35,
    "blur_px": 1.5,
    "noise_levels": 1.8,
    "noise_correlation_px": 2.6,
    "white_levels": 0.48,
    "invalid_edge": 0.016,
    "invalid_core": 0.0,
    "edge_px": 3,
    "jpeg_quality": 95,
}


@pytest.fixture(scope="session")
def rig_grasp() -> dict:
    """The composed ``grasp`` config (full profile) as a plain dict, its camera with
    :data:`KINECT` (what :func:`rsn.grasp.perception.depth_model.camera_settings` gives a stage)."""
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config")
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    grasp["camera"]["kinect"] = dict(KINECT)
    return grasp


@pytest.fixture
def write_depth_model():
    """Stand in for stage grasp_depth_model: writes :data:`KINECT` at a config's
    ``paths.grasp_depth_model``."""

    def write(cfg) -> None:
        path = Path(cfg.paths.grasp_depth_model)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps({"parameters": KINECT}))

    return write


@pytest.fixture(scope="session")
def rig_calibration(rig_grasp):
    """The rig's sensor gains ``(4,)`` and calibration (seed 1), once per session."""
    params = RigParams.from_config(rig_grasp["rig"])
    gains = sensor_gains(1, params.sensor_gain_spread)
    control = Gains.from_config(rig_grasp["control"])
    return gains, calibrate(params, control, gains, 1, **rig_grasp["calibration"])


@pytest.fixture(scope="session")
def real_frame(raw_root: Path) -> dict[str, np.ndarray]:
    """Original 1 of the dataset: color (H, W, 3) uint8, depth (H, W) uint8, pile (H, W) uint8."""
    base = raw_root / "instrument_segmentation_dataset"
    color = cv2.imread(str(base / "image_original/color_1.jpg"), cv2.IMREAD_COLOR)
    depth = cv2.imread(str(base / "image_original/depth_1.jpg"), cv2.IMREAD_GRAYSCALE)
    _, pile = rasterise(read_annotation(base / "annotations/color_1.xml"))
    return {"color": color, "depth": depth, "pile": pile}

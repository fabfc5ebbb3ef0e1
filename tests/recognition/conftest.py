"""Synthetic pad images with analytically known instruments, and a tiny recognition store."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np
import pytest

from rsn.imagestore import write_store
from rsn.recognition.settings import BackgroundSettings

PAD_BGR = (221, 209, 210)
STEEL_BGR = (127, 138, 146)


def pad(height: int, width: int, *, seed: int = 0, noise: float = 2.0) -> np.ndarray:
    """A lavender pad with a gentle left-to-right illumination gradient and pixel noise."""
    rng = np.random.default_rng(seed)
    ramp = np.linspace(-6.0, 6.0, width)[None, :, None]
    noise_px = rng.normal(0, noise, (height, width, 3))
    image = np.asarray(PAD_BGR, float)[None, None, :] + ramp + noise_px
    return np.clip(np.rint(image), 0, 255).astype(np.uint8)


def instrument_mask(
    height: int, width: int, kind: int, *, angle_deg: float = 0.0, center=None, length: int = 150
) -> np.ndarray:
    """(H, W) uint8 255 on a synthetic instrument of class `kind` (0..4), its shaft along x
    before a counter-clockwise rotation by `angle_deg` about `center`.

    0: a plain bar; 1: bar + one ring at the handle end; 2: bar + two rings; 3: bar + two rings +
    a knob at the tip; 4: a wide bar with a crossbar at the handle end.
    """
    cx, cy = center if center is not None else (width // 2, height // 2)
    mask = np.zeros((height, width), np.uint8)
    left, right = cx - length // 2, cx + length // 2
    thickness = 12 if kind == 4 else 6
    cv2.rectangle(mask, (left, cy - thickness // 2), (right, cy + thickness // 2), 255, -1)
    if kind in (1, 2, 3):
        cv2.circle(mask, (right, cy - 10), 12, 255, 4)
    if kind in (2, 3):
        cv2.circle(mask, (right, cy + 10), 12, 255, 4)
    if kind == 3:
        cv2.circle(mask, (left, cy), 6, 255, -1)
    if kind == 4:
        cv2.rectangle(mask, (right - 8, cy - 25), (right, cy + 25), 255, -1)
    rotation = cv2.getRotationMatrix2D((float(cx), float(cy)), angle_deg, 1.0)
    return cv2.warpAffine(mask, rotation, (width, height), flags=cv2.INTER_NEAREST)


def pad_image(
    height: int, width: int, kind: int, *, angle_deg: float = 0.0, seed: int = 0, center=None
) -> np.ndarray:
    """A pad image with instrument `kind` drawn in steel colour."""
    image = pad(height, width, seed=seed)
    image[instrument_mask(height, width, kind, angle_deg=angle_deg, center=center) > 0] = STEEL_BGR
    return image


def background_settings(method: str, *, var_threshold: float) -> BackgroundSettings:
    """The background settings of the synthetic pads: the paper's config (conf/recognition)
    but `var_threshold` and the smoothing (the synthetic rings are 4 px wire: a 7 px opening
    would cut them off)."""
    return BackgroundSettings(
        method=method,
        ring_px=6,
        inset_px=4,
        fit_step_px=4,
        outlier_sigmas=3.0,
        iterations=2,
        denoise_px=5,
        shading_window_px=41,
        shading_scale=4,
        shading_tolerance=0.05,
        shading_min_fraction=0.2,
        chroma_exclude_sigmas=6.0,
        chroma_near_sigmas=3.0,
        chroma_near_px=4,
        chroma_variance_scale=1.5,
        chroma_clip_sigmas=3.0,
        chroma_edge_tolerance=0.1,
        chroma_flat_ratio=0.85,
        var_threshold=var_threshold,
        smooth_px=3,
    )


# Each class at its own image size, like the real recognition set.
CLASS_SIZES = [(242, 301), (232, 300), (229, 302), (234, 297), (236, 297)]


@pytest.fixture(scope="session")
def tiny_store(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A recognition store: 5 classes x 4 groups x 4 variants (rotations), 80 images."""
    path = tmp_path_factory.mktemp("recognition") / "store"
    samples = []
    sample = 0
    for kind, (height, width) in enumerate(CLASS_SIZES):
        for group in range(4):
            for variant, angle in enumerate((0, 45, 90, 135)):
                image = pad_image(height, width, kind, angle_deg=angle + 7 * group, seed=sample)
                meta = {
                    "sample": sample,
                    "cls": kind,
                    "group": kind * 10 + group,
                    "original": kind * 10 + group,
                    "variant": variant,
                    "angle": angle,
                    "mirror": 0,
                    "pca": 0,
                }
                samples.append((meta, {"image": image}))
                sample += 1
    write_store(path, samples)
    return path

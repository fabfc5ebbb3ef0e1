"""Reading the dataset's JPEG images, and comparing images."""

from __future__ import annotations

from pathlib import Path

import cv2
import numpy as np


def read_image(path: Path, *, color: bool) -> np.ndarray:
    """Decode the JPEG at `path`: ``(H, W, 3)`` BGR or ``(H, W)`` gray uint8.

    Raises
    ------
    ValueError
        Naming `path`, when it is missing or not a decodable image.
    """
    if not path.is_file():
        raise ValueError(f"{path}: image file missing")
    image = cv2.imread(str(path), cv2.IMREAD_COLOR if color else cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise ValueError(f"{path}: corrupt or unreadable image")
    return image


def psnr(ours: np.ndarray, theirs: np.ndarray, mask: np.ndarray | None = None) -> float:
    """Peak signal-to-noise ratio (dB) of two uint8 images, over the pixels in `mask` if given.

    Parameters
    ----------
    ours, theirs : (H, W) or (H, W, C) uint8
    mask : (H, W) bool, optional
    """
    difference = ours.astype(np.float64) - theirs
    mse = np.mean((difference[mask] if mask is not None else difference) ** 2)
    return float(10 * np.log10(255.0**2 / mse)) if mse > 0 else float("inf")

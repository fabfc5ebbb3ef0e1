"""Random training patches per class ("Codebook Generation", eq. 2)."""

from __future__ import annotations

import cv2
import numpy as np


def patch_corners(
    region: np.ndarray, *, size: int, count: int, rng: np.random.Generator
) -> np.ndarray:
    """Top-left corners of up to `count` random `size` x `size` windows lying wholly in `region`.

    Parameters
    ----------
    region : (H, W) bool
        Where the class is (e.g. instrument pixels inside the mayo mask).
    size, count : int, keyword-only
        Window side and the number wanted (the paper's w and N).
    rng : numpy.random.Generator, keyword-only

    Returns
    -------
    (n, 2) int64
        ``(row, col)`` corners, drawn without replacement; ``n = min(count, windows available)``.
    """
    height, width = region.shape
    if height < size or width < size:
        return np.empty((0, 2), np.int64)
    # Window sums from the integral image: a window is admissible when all its pixels are in.
    integral = cv2.integral(region.astype(np.uint8), sdepth=cv2.CV_32S)
    sums = (
        integral[size:, size:]
        - integral[:-size, size:]
        - integral[size:, :-size]
        + integral[:-size, :-size]
    )
    rows, cols = np.nonzero(sums == size * size)
    if rows.size == 0:
        return np.empty((0, 2), np.int64)
    chosen = rng.choice(rows.size, size=min(count, rows.size), replace=False)
    return np.stack([rows[chosen], cols[chosen]], axis=1).astype(np.int64)


def cut_patches(image: np.ndarray, corners: np.ndarray, size: int) -> np.ndarray:
    """The windows of `image` ``(H, W[, C])`` at `corners` ``(n, 2)``: ``(n, size, size[, C])``."""
    offsets = np.arange(size)
    rows = corners[:, 0, None, None] + offsets[None, :, None]
    cols = corners[:, 1, None, None] + offsets[None, None, :]
    return image[rows, cols]

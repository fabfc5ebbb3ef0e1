"""The paper's 106-dimensional patch descriptor ("Codebook Generation", feature list).

Blocks, in this order (:data:`FEATURE_BLOCKS`):

=============  ====  ==========================================================
gray_hist        16  grayscale histogram, 16 bins over [0, 256), sums to 1
hue_hist         16  hue histogram (OpenCV ``HSV_FULL``, hue in [0, 256)), sums to 1
sat_hist         16  saturation histogram, sums to 1
hog              36  HOG on grayscale: 9 orientations, 8x8 cells, one 2x2-cell block
                     (16x16 patch), L2-Hys; identical to ``skimage.feature.hog``
gray_stats        3  gray mean, standard deviation, mean absolute Laplacian
depth_hist       16  raw depth histogram, sums to 1
depth_stats       3  depth mean, standard deviation, mean absolute Laplacian
=============  ====  ==========================================================

The paper's "mean of the Laplacian image" is read as the mean *absolute* Laplacian: the signed
mean of a discrete Laplacian over a window is a boundary term that is near zero for any texture,
while the absolute mean measures how much fine structure the patch holds, which is what a
descriptor needs. The Laplacian is the 4-neighbour kernel with reflected borders.
"""

from __future__ import annotations

import cv2
import numpy as np

HIST_BINS = 16
HOG_ORIENTATIONS = 9
HOG_CELL = 8
FEATURE_BLOCKS: dict[str, slice] = {
    "gray_hist": slice(0, 16),
    "hue_hist": slice(16, 32),
    "sat_hist": slice(32, 48),
    "hog": slice(48, 84),
    "gray_stats": slice(84, 87),
    "depth_hist": slice(87, 103),
    "depth_stats": slice(103, 106),
}
FEATURE_DIM = 106
_HOG_EPS = 1e-5


def patch_features(colors: np.ndarray, depths: np.ndarray) -> np.ndarray:
    """The 106-dimensional descriptor of each patch.

    Parameters
    ----------
    colors : (N, w, w, 3) uint8
        BGR colour patches.
    depths : (N, w, w) uint8
        The matching raw depth patches.

    Returns
    -------
    (N, 106) float64
        One row per patch, blocks as in :data:`FEATURE_BLOCKS`.
    """
    if colors.dtype != np.uint8 or colors.ndim != 4 or colors.shape[3] != 3:
        raise ValueError(
            f"colour patches must be (N, w, w, 3) uint8, got {colors.shape} {colors.dtype}"
        )
    if depths.dtype != np.uint8 or depths.shape != colors.shape[:3]:
        raise ValueError(
            f"depth patches must be (N, w, w) uint8 matching {colors.shape[:3]}, "
            f"got {depths.shape} {depths.dtype}"
        )
    count, size = colors.shape[:2]
    if size != 2 * HOG_CELL or colors.shape[2] != size:
        raise ValueError(
            f"patches must be {2 * HOG_CELL}x{2 * HOG_CELL} (one HOG block), got {size}"
        )
    features = np.empty((count, FEATURE_DIM))
    if count == 0:
        return features
    strip = colors.reshape(count * size, size, 3)
    gray = cv2.cvtColor(strip, cv2.COLOR_BGR2GRAY).reshape(count, size, size)
    hsv = cv2.cvtColor(strip, cv2.COLOR_BGR2HSV_FULL).reshape(count, size, size, 3)
    features[:, FEATURE_BLOCKS["gray_hist"]] = _histograms(gray)
    features[:, FEATURE_BLOCKS["hue_hist"]] = _histograms(hsv[..., 0])
    features[:, FEATURE_BLOCKS["sat_hist"]] = _histograms(hsv[..., 1])
    features[:, FEATURE_BLOCKS["hog"]] = hog_block(gray)
    features[:, FEATURE_BLOCKS["gray_stats"]] = _global_stats(gray)
    features[:, FEATURE_BLOCKS["depth_hist"]] = _histograms(depths)
    features[:, FEATURE_BLOCKS["depth_stats"]] = _global_stats(depths)
    return features


def _histograms(values: np.ndarray) -> np.ndarray:
    """(N, w, w) uint8 -> (N, 16) normalised histograms over [0, 256)."""
    count = values.shape[0]
    bins = (values.reshape(count, -1) >> 4).astype(np.intp)
    offsets = np.arange(count)[:, None] * HIST_BINS
    counts = np.bincount((bins + offsets).ravel(), minlength=count * HIST_BINS)
    return counts.reshape(count, HIST_BINS) / bins.shape[1]


def _global_stats(values: np.ndarray) -> np.ndarray:
    """(N, w, w) uint8 -> (N, 3): mean, standard deviation, mean absolute Laplacian."""
    flat = values.reshape(values.shape[0], -1).astype(np.float64)
    return np.stack([flat.mean(1), flat.std(1), np.abs(laplacian(values)).mean((1, 2))], axis=1)


def laplacian(values: np.ndarray) -> np.ndarray:
    """4-neighbour Laplacian of each (w, w) image in `values` (N, w, w), borders reflected.

    Equals ``cv2.Laplacian(image, cv2.CV_64F, ksize=1)`` (OpenCV's default ``BORDER_REFLECT_101``).
    """
    padded = np.pad(values.astype(np.float64), ((0, 0), (1, 1), (1, 1)), mode="reflect")
    centre = padded[:, 1:-1, 1:-1]
    return (
        padded[:, :-2, 1:-1] + padded[:, 2:, 1:-1] + padded[:, 1:-1, :-2] + padded[:, 1:-1, 2:]
    ) - 4.0 * centre


def hog_block(gray: np.ndarray) -> np.ndarray:
    """HOG of each 16x16 grayscale patch, vectorised.

    Same numbers as ``skimage.feature.hog(patch, orientations=9, pixels_per_cell=(8, 8),
    cells_per_block=(2, 2), block_norm="L2-Hys")``: central-difference gradients (zero on the
    border), unsigned orientation in 9 bins of 20 degrees without interpolation, cell histograms of
    gradient magnitude divided by the cell area, L2-Hys over the one block.

    Parameters
    ----------
    gray : (N, 16, 16) uint8 or float

    Returns
    -------
    (N, 36) float64
        Cells in row-major order (top-left, top-right, bottom-left, bottom-right), 9 bins each.
    """
    image = gray.astype(np.float64)
    count = image.shape[0]
    g_row = np.zeros_like(image)
    g_col = np.zeros_like(image)
    g_row[:, 1:-1, :] = image[:, 2:, :] - image[:, :-2, :]
    g_col[:, :, 1:-1] = image[:, :, 2:] - image[:, :, :-2]
    magnitude = np.hypot(g_col, g_row)
    orientation = np.rad2deg(np.arctan2(g_row, g_col)) % 180
    bins = np.minimum((orientation // (180 / HOG_ORIENTATIONS)).astype(np.intp), 8)
    cell_row = (np.arange(2 * HOG_CELL) // HOG_CELL)[:, None]
    cell_col = (np.arange(2 * HOG_CELL) // HOG_CELL)[None, :]
    slot = (cell_row * 2 + cell_col) * HOG_ORIENTATIONS + bins
    slot = slot + np.arange(count)[:, None, None] * (4 * HOG_ORIENTATIONS)
    cells = np.bincount(slot.ravel(), weights=magnitude.ravel(), minlength=count * 36)
    block = cells.reshape(count, 36) / (HOG_CELL * HOG_CELL)
    block = block / np.sqrt((block**2).sum(1, keepdims=True) + _HOG_EPS**2)
    block = np.minimum(block, 0.2)
    return block / np.sqrt((block**2).sum(1, keepdims=True) + _HOG_EPS**2)

"""Weighted histogram backprojection and the likelihood ratio of eq. 5 ("Segmentation").

``L(x, y) = P(c1) sum_k w1_k hist1_k(h, s) / (P(c0) sum_k w0_k hist0_k(h, s))`` depends on the
pixel only through its hue-saturation bin (h, s), so the whole ratio is one 256 x 256 table,
computed once per codebook pair: segmenting a frame is a colour conversion and one lookup, and
for a fixed threshold rho the lookup is one ``cv2.calcBackProject`` of the 0/255 table
``[L > rho]``.

Empty bins: a bin seen in neither class's training pixels would be 0/0; ``epsilon`` is added to
both weighted likelihoods, so such a bin gets L = 1 and a bin seen in one class only gets a large
but finite ratio.
"""

from __future__ import annotations

import cv2
import numpy as np

from rsn.segmentation.codebook import HS_BINS, Codebook

_RANGES = [0, 256, 0, 256]


def hue_saturation_index(color: np.ndarray) -> np.ndarray:
    """Flat hue-saturation bin ``hue * 256 + saturation`` (OpenCV ``HSV_FULL``) of each pixel.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR

    Returns
    -------
    (H, W) int32
    """
    hsv = cv2.cvtColor(color, cv2.COLOR_BGR2HSV_FULL)
    return (hsv[..., 0].astype(np.int32) << 8) | hsv[..., 1]


def log_ratio_table(foreground: Codebook, background: Codebook, *, epsilon: float) -> np.ndarray:
    """``log10 L`` of eq. 5 for every (hue, saturation) bin: ``(256, 256) float64``."""
    numerator = foreground.prior * foreground.likelihood_table() + epsilon
    denominator = background.prior * background.likelihood_table() + epsilon
    return np.log10(numerator) - np.log10(denominator)


def log_likelihood_ratio(color: np.ndarray, table: np.ndarray) -> np.ndarray:
    """``log10 L(x, y)`` of every pixel of `color` ``(H, W, 3) uint8``: ``(H, W) float64``."""
    return table.ravel()[hue_saturation_index(color)]


def mask_histogram(table: np.ndarray, log10_rho: float) -> np.ndarray:
    """``255 * [L > rho]`` per bin, ``(256, 256) float32``: the histogram to backproject."""
    return np.where(table > log10_rho, 255.0, 0.0).astype(np.float32)


def segment_frame(color: np.ndarray, histogram: np.ndarray, mayo: np.ndarray) -> np.ndarray:
    """Foreground mask of one frame: ``L > rho`` inside the mayo mask.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR
    histogram : (256, 256) float32
        :func:`mask_histogram` of the codebooks' ratio table.
    mayo : (H, W) uint8
        M_mayo (0/255).

    Returns
    -------
    (H, W) uint8
        255 = instrument.
    """
    if histogram.shape != (HS_BINS, HS_BINS):
        raise ValueError(f"mask histogram must be 256 x 256, got {histogram.shape}")
    hsv = cv2.cvtColor(color, cv2.COLOR_BGR2HSV_FULL)
    projected = cv2.calcBackProject([hsv], [0, 1], histogram, _RANGES, 1)
    return cv2.bitwise_and(projected, mayo)

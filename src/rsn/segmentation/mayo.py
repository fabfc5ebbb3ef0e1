"""Mayo-stand mask from the depth image ("Mayo Segmentation", Figure 4).

Otsu's threshold on the raw depth (or, as an option, the triangle threshold) gives the
foreground mask M_fg; of its outer contours, the most rectangular one, filled, is M_mayo.

The paper defines rectangularity as "the ratio of the width to the height of the rotated bounding
box". Read literally that is an aspect ratio, which rewards thin slivers of noise and says nothing
about how rectangular a contour is; we use the usual definition, the contour's area over the area
of its rotated bounding box (1 for a rectangle, pi/4 for a disc), among contours that cover at
least ``min_area_fraction`` of the frame (which keeps specks from winning with a perfect score).
"""

from __future__ import annotations

import cv2
import numpy as np

_THRESHOLDS = {"otsu": cv2.THRESH_OTSU, "triangle": cv2.THRESH_TRIANGLE}


def depth_foreground(depth: np.ndarray, *, threshold: str) -> np.ndarray:
    """M_fg: ``(H, W) uint8`` 0/255, the pixels of `depth` ``(H, W) uint8`` above the threshold.

    `threshold` is ``"otsu"`` (the paper's) or ``"triangle"``, computed on the whole frame.
    """
    if threshold not in _THRESHOLDS:
        raise ValueError(f"unknown depth threshold {threshold!r}; use one of {sorted(_THRESHOLDS)}")
    _, foreground = cv2.threshold(depth, 0, 255, cv2.THRESH_BINARY + _THRESHOLDS[threshold])
    return foreground


def rectangularity(contour: np.ndarray) -> float:
    """Area of `contour` (OpenCV ``(n, 1, 2)`` int32) over the area of its rotated bounding box."""
    (_, _), (width, height), _ = cv2.minAreaRect(contour)
    box = width * height
    return float(cv2.contourArea(contour) / box) if box > 0 else 0.0


def mayo_mask(depth: np.ndarray, *, threshold: str, min_area_fraction: float) -> np.ndarray:
    """M_mayo of one frame.

    Parameters
    ----------
    depth : (H, W) uint8
        Raw depth image.
    threshold : str, keyword-only
        ``"otsu"`` or ``"triangle"`` (:func:`depth_foreground`).
    min_area_fraction : float, keyword-only
        Smallest contour area, as a fraction of ``H * W``, that may be the mayo stand.

    Returns
    -------
    (H, W) uint8
        255 inside the most rectangular large contour of M_fg (filled), 0 elsewhere.

    Raises
    ------
    ValueError
        If `depth` is not a 2-D uint8 image, or no contour is large enough (an empty mayo mask).
    """
    if depth.ndim != 2 or depth.dtype != np.uint8:
        raise ValueError(f"depth must be (H, W) uint8, got {depth.shape} {depth.dtype}")
    contours, _ = cv2.findContours(
        depth_foreground(depth, threshold=threshold), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE
    )
    min_area = min_area_fraction * depth.size
    candidates = [c for c in contours if cv2.contourArea(c) >= min_area]
    if not candidates:
        raise ValueError(
            f"empty mayo mask: no depth contour covers {min_area_fraction:.0%} of the frame"
        )
    best = max(candidates, key=rectangularity)
    mask = np.zeros(depth.shape, np.uint8)
    cv2.drawContours(mask, [best], -1, 255, thickness=cv2.FILLED)
    return mask


def mask_iou(first: np.ndarray, second: np.ndarray) -> float:
    """Intersection over union of two ``(H, W)`` masks (nonzero = inside); 1.0 if both are empty."""
    a, b = first > 0, second > 0
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 1.0

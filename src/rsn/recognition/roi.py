"""The region of interest ``R``: the instrument rotated upright, handle down, and cropped.

The paper fits a straight line to the object's contour as its major axis, rotates the object
so that the axis is vertical, rotates it by another 180 degrees when the upper half holds more
of the object's area than the lower half (the handle, where most of the mass is), and clips it.

Bad input is handled here, once, for every feature that needs the contour:

* no foreground blob of at least ``min_area_px`` pixels: :class:`NoForegroundError`;
* the pad's edge or the frame seen along a border: pieces wholly within ``edge_band_px`` of a
  side are dropped;
* several blobs: the largest is the instrument; ``n_blobs`` counts the blobs of at least
  ``blob_fraction`` of its area, so a caller can report images with more than one candidate;
* the instrument touching the image border: kept (its visible part is what the camera saw) and
  flagged ``touches_border``.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

# 16-bit labels: an image of a few hundred pixels a side has far fewer than 65,536 blobs, and
# OpenCV labels twice as fast in 16 bits.
_LABELS = cv2.CV_16U


class NoForegroundError(ValueError):
    """The foreground mask holds no blob large enough to be an instrument."""


@dataclass(frozen=True)
class Roi:
    """The instrument found in one pad image.

    Attributes
    ----------
    image : (h, w) or (h, w, 3) uint8
        ``R``: the instrument upright, its larger half at the bottom, cropped to its extent.
    mask : (h, w) uint8
        The instrument's pixels in ``R`` (255).
    contour : (N, 2) int32
        The instrument's outer contour in the input image's ``(x, y)`` pixel coordinates.
    upright_contour : (N, 2) float64
        The same contour in ``R``'s coordinates (upright, larger half down).
    angle_deg : float
        Counter-clockwise rotation applied to bring the major axis upright (after the flip).
    n_blobs : int
        Foreground blobs of at least ``blob_fraction`` of the largest one's area (1 = clean).
    touches_border : bool
        Whether the instrument reaches the image border.
    """

    image: np.ndarray
    mask: np.ndarray
    contour: np.ndarray
    upright_contour: np.ndarray
    angle_deg: float
    n_blobs: int
    touches_border: bool


def extract_roi(
    image: np.ndarray,
    mask: np.ndarray,
    *,
    min_area_px: int,
    blob_fraction: float,
    group_px: int,
    edge_band_px: int,
    margin_px: int,
) -> Roi:
    """Find the instrument in `mask` and cut ``R`` out of `image`.

    Parameters
    ----------
    image : (H, W) or (H, W, 3) uint8
        The pad image (grey or BGR).
    mask : (H, W) uint8
        Foreground mask (non-zero = foreground), e.g. from
        :func:`rsn.recognition.background.foreground_mask`.
    min_area_px : int, keyword-only
        Smallest blob taken for an instrument.
    blob_fraction : float, keyword-only
        A blob counts towards ``n_blobs`` when its area is at least this fraction of the largest.
    group_px : int, keyword-only
        Foreground pieces closer than this are one blob (a closing of this size joins them; the
        contour is the joined blob's outline).
    edge_band_px : int, keyword-only
        Foreground pieces lying wholly within this distance of one image side are the pad's
        edge or the camera's frame, not an instrument, and are dropped first (an instrument that
        reaches the border also reaches far inside it).
    margin_px : int, keyword-only
        Pad-coloured border kept around the instrument in ``R``.

    Raises
    ------
    NoForegroundError
        When no blob has `min_area_px` pixels.
    """
    if mask.shape != image.shape[:2]:
        raise ValueError(f"mask {mask.shape} and image {image.shape} differ in size")
    foreground = _drop_edge_strips((mask > 0).astype(np.uint8), edge_band_px)
    # Steel parts close to the pad's colour can split an instrument into pieces; pieces closer
    # than group_px are one instrument, joined by a closing of that size.
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (group_px, group_px))
    grouped = cv2.morphologyEx(foreground, cv2.MORPH_CLOSE, kernel) if group_px > 1 else foreground
    count, labels, stats, _ = cv2.connectedComponentsWithStats(
        grouped, connectivity=8, ltype=_LABELS
    )
    areas = stats[1:, cv2.CC_STAT_AREA]
    if count < 2 or areas.max() < min_area_px:
        largest = 0 if count < 2 else int(areas.max())
        raise NoForegroundError(
            f"no foreground blob of at least {min_area_px} px (largest: {largest} px)"
        )
    best = int(np.argmax(areas))
    n_blobs = int(np.count_nonzero(areas >= blob_fraction * areas[best]))
    left, top, width, height = stats[1 + best, :4]
    touches_border = bool(
        left == 0 or top == 0 or left + width == mask.shape[1] or top + height == mask.shape[0]
    )
    blob = cv2.compare(labels, best + 1, cv2.CMP_EQ)
    contours, _ = cv2.findContours(blob, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    contour = max(contours, key=cv2.contourArea).reshape(-1, 2)
    # The area test for the flip counts the instrument's own pixels, not the bridges.
    blob &= foreground * 255

    vx, vy, cx, cy = cv2.fitLine(contour.astype(np.float32), cv2.DIST_L2, 0, 0.01, 0.01).ravel()
    # Rotating by this angle (counter-clockwise, image y down) maps the axis (vx, vy) onto the
    # vertical; which way up is decided by the area test below.
    angle = float(np.degrees(np.arctan2(vy, vx))) - 90.0
    rotation = cv2.getRotationMatrix2D((float(cx), float(cy)), angle, 1.0)
    corners = contour @ rotation[:, :2].T + rotation[:, 2]
    low = np.floor(corners.min(axis=0)) - margin_px
    high = np.ceil(corners.max(axis=0)) + margin_px
    rotation[:, 2] -= low
    size = (int(high[0] - low[0]) + 1, int(high[1] - low[1]) + 1)
    roi = cv2.warpAffine(
        image, rotation, size, flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE
    )
    roi_mask = cv2.warpAffine(blob, rotation, size, flags=cv2.INTER_NEAREST)

    half = roi_mask.shape[0] // 2
    upper = np.count_nonzero(roi_mask[:half])
    lower = np.count_nonzero(roi_mask[roi_mask.shape[0] - half :])
    upright = contour @ rotation[:, :2].T + rotation[:, 2]
    if upper > lower:
        roi, roi_mask = roi[::-1, ::-1], roi_mask[::-1, ::-1]
        upright = np.array([size[0] - 1, size[1] - 1]) - upright
        angle += 180.0
    return Roi(
        image=np.ascontiguousarray(roi),
        mask=np.ascontiguousarray(roi_mask),
        contour=contour.astype(np.int32),
        upright_contour=upright,
        angle_deg=float((angle + 180.0) % 360.0 - 180.0),
        n_blobs=n_blobs,
        touches_border=touches_border,
    )


def _drop_edge_strips(foreground: np.ndarray, band: int) -> np.ndarray:
    if band <= 0:
        return foreground
    count, labels, stats, _ = cv2.connectedComponentsWithStats(
        foreground, connectivity=8, ltype=_LABELS
    )
    height, width = foreground.shape
    left, top = stats[1:, cv2.CC_STAT_LEFT], stats[1:, cv2.CC_STAT_TOP]
    right = left + stats[1:, cv2.CC_STAT_WIDTH]
    bottom = top + stats[1:, cv2.CC_STAT_HEIGHT]
    strip = (right <= band) | (left >= width - band) | (bottom <= band) | (top >= height - band)
    kept = foreground.copy()
    for label in np.flatnonzero(strip) + 1:
        kept[cv2.compare(labels, int(label), cv2.CMP_EQ) > 0] = 0
    return kept

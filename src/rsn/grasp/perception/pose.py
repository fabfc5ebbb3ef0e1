"""Pose of a segmented pile (paper, "Pose Estimation", Figure 6).

1. Edges of the instruments (Canny on a grey image around the pile, kept inside it) and line
   segments on them
   (probabilistic Hough transform); a majority vote over the segments' directions gives the
   pile's dominant direction: each segment votes for every direction within half a bin
   (``angle_bin_deg``) of its own, and the supporters of the most voted one are averaged.
2. The line perpendicular to it through the pile's centroid and its intersections with the
   pile's outer contour (its first and last pile pixel: the chord). The end nearer the robot
   (the image bottom: larger row) is the initial grasp point.
3. The depth profile along the chord at the pile's pixels (gaps between instruments, which
   show the tray, are left out), heights normalised by the 8-bit depth range
   (``h = depth / 255``; zero depth, a Kinect hole, is left out), and its standard deviation
   ``sigma_h`` (population form, the paper's formula); ``sigma_h > sigma_ref`` calls the pile
   standing, else flat.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class PoseEstimate:
    """The pose of one pile, in image coordinates ``(col, row)``.

    Attributes
    ----------
    direction : (2,) float64
        Unit vector of the dominant direction.
    centroid, grasp_point, far_point : (2,) float64
        Pile centroid; the chord's ends (grasp point: the end nearer the image bottom).
    chord : (N, 2) float64
        The sample points along the chord, from the grasp point inwards (0.5 px apart).
    profile : (M,) float64
        Normalised heights ``depth / 255`` at the chord's samples that lie in the pile and
        have a valid (nonzero) depth, grasp end first.
    profile_offset : (M,) float64
        Distance in pixels of each profile sample from the grasp point.
    sigma_h : float
        Standard deviation of `profile`.
    lines : (K, 4) int32
        Hough segments ``(x1, y1, x2, y2)``.
    from_hough : bool
        False when no segment was found and the direction is the mask's principal axis.
    """

    direction: np.ndarray
    centroid: np.ndarray
    grasp_point: np.ndarray
    far_point: np.ndarray
    chord: np.ndarray
    profile: np.ndarray
    profile_offset: np.ndarray
    sigma_h: float
    lines: np.ndarray
    from_hough: bool

    def standing(self, sigma_ref: float) -> bool:
        """The paper's call: standing when ``sigma_h > sigma_ref``."""
        return self.sigma_h > sigma_ref


def estimate_pose(
    mask: np.ndarray,
    depth: np.ndarray,
    *,
    image: np.ndarray | None = None,
    canny_low: int = 50,
    canny_high: int = 150,
    hough_threshold: int = 15,
    min_line_length: int = 15,
    max_line_gap: int = 3,
    angle_bin_deg: float = 10.0,
    name: str = "pile",
) -> PoseEstimate:
    """Estimate the dominant direction, grasp point and depth profile of one pile.

    Parameters
    ----------
    mask : (H, W) bool or uint8
        The pile (nonzero inside).
    depth : (H, W) uint8
        Depth image (larger = nearer the camera, as the dataset's ``depth_N.jpg``).
    image : (H, W) uint8 or (H, W, 3) uint8 BGR, optional, keyword-only
        Image whose edges vote for the direction (default: `depth`).
    canny_low, canny_high, hough_threshold, min_line_length, max_line_gap : int, keyword-only
        ``cv2.Canny`` and ``cv2.HoughLinesP`` settings.
    angle_bin_deg : float, keyword-only
        Width of the (sliding) direction bin of the vote, degrees.
    name : str, keyword-only
        Names the input in error messages (e.g. the image file).

    Raises
    ------
    ValueError
        Empty mask, or mask/depth of different sizes.
    """
    mask = np.asarray(mask) > 0
    depth = np.asarray(depth)
    if mask.shape != depth.shape[:2]:
        raise ValueError(f"{name}: mask {mask.shape} and depth {depth.shape} differ in size")
    if not mask.any():
        raise ValueError(f"{name}: the pile mask is empty (no pixel set); nothing to estimate")
    grey = depth if image is None else image
    if grey.ndim == 3:
        grey = cv2.cvtColor(grey, cv2.COLOR_BGR2GRAY)
    inside = cv2.dilate(mask.astype(np.uint8), np.ones((5, 5), np.uint8)) > 0
    edges = _edges_near(np.ascontiguousarray(grey, dtype=np.uint8), inside, canny_low, canny_high)
    lines = cv2.HoughLinesP(
        edges,
        1,
        np.pi / 180,
        hough_threshold,
        minLineLength=min_line_length,
        maxLineGap=max_line_gap,
    )
    lines = np.zeros((0, 4), np.int32) if lines is None else lines.reshape(-1, 4).astype(np.int32)
    rows, cols = np.nonzero(mask)
    centroid = np.array([cols.mean(), rows.mean()])
    direction = _vote(lines, angle_bin_deg) if len(lines) else _principal_axis(cols, rows)
    perpendicular = np.array([-direction[1], direction[0]])
    chord = _chord(mask, centroid, perpendicular)
    if chord[0, 1] < chord[-1, 1] or (chord[0, 1] == chord[-1, 1] and chord[0, 0] > chord[-1, 0]):
        chord = chord[::-1]
    pixels = np.round(chord).astype(int)
    values = depth[pixels[:, 1], pixels[:, 0]].astype(float)
    valid = (values > 0) & mask[pixels[:, 1], pixels[:, 0]]
    if not valid.any():
        raise ValueError(f"{name}: no valid (nonzero) depth along the pile's scan line")
    offsets = np.linalg.norm(chord - chord[0], axis=1)
    profile = values[valid] / 255.0
    return PoseEstimate(
        direction=direction,
        centroid=centroid,
        grasp_point=chord[0],
        far_point=chord[-1],
        chord=chord,
        profile=profile,
        profile_offset=offsets[valid],
        sigma_h=float(profile.std()),
        lines=lines,
        from_hough=bool(len(lines)),
    )


def _edges_near(grey: np.ndarray, inside: np.ndarray, low: int, high: int) -> np.ndarray:
    # Canny on the pile's neighbourhood only (its box and the Sobel's reach), so that its
    # hysteresis cannot link the pile's weak edges through what lies far outside it: the
    # same pile gives the same edges whatever else the image shows.
    rows, cols = np.nonzero(inside)
    top, left = max(rows.min() - 2, 0), max(cols.min() - 2, 0)
    bottom, right = rows.max() + 3, cols.max() + 3
    edges = np.zeros(grey.shape, np.uint8)
    edges[top:bottom, left:right] = cv2.Canny(
        np.ascontiguousarray(grey[top:bottom, left:right]), low, high
    )
    edges[~inside] = 0
    return edges


def _vote(lines: np.ndarray, bin_deg: float) -> np.ndarray:
    # One vote per segment. A segment's direction collects the votes of every segment within
    # half a bin of it (a sliding bin, so that no fixed bin edge splits one direction's votes);
    # the most voted direction's supporters are averaged (directions live on [0, 180)).
    angles = np.arctan2(lines[:, 3] - lines[:, 1], lines[:, 2] - lines[:, 0]) % np.pi
    difference = np.abs((angles[:, None] - angles[None, :] + np.pi / 2) % np.pi - np.pi / 2)
    support = difference <= np.radians(bin_deg) / 2
    winner = int(np.argmax(support.sum(axis=1)))
    chosen = angles[support[winner]]
    mean = np.angle(np.exp(2j * chosen).mean()) / 2
    return np.array([np.cos(mean), np.sin(mean)])


def _principal_axis(cols: np.ndarray, rows: np.ndarray) -> np.ndarray:
    points = np.column_stack([cols, rows]).astype(float)
    points -= points.mean(axis=0)
    _, vectors = np.linalg.eigh(points.T @ points)
    return vectors[:, -1]


def _chord(mask: np.ndarray, centroid: np.ndarray, step: np.ndarray) -> np.ndarray:
    # Samples of the line through `centroid` along `step`, 0.5 px apart, from its first to its
    # last pile pixel: the line's intersections with the pile's outer contour are the ends.
    height, width = mask.shape
    reach = float(np.hypot(height, width))
    t = np.arange(-reach, reach + 0.5, 0.5)
    points = centroid + t[:, None] * step
    pixels = np.round(points).astype(int)
    in_image = (
        (pixels[:, 0] >= 0) & (pixels[:, 0] < width) & (pixels[:, 1] >= 0) & (pixels[:, 1] < height)
    )
    inside = np.zeros(len(t), bool)
    inside[in_image] = mask[pixels[in_image, 1], pixels[in_image, 0]]
    hits = np.flatnonzero(inside)
    if len(hits) == 0:
        raise ValueError("the scan line through the centroid meets no pile pixel")
    return points[hits[0] : hits[-1] + 1]

"""The paper's two baselines, grabCut and morphological geodesic active contours (Figure 11).

Both start, as in the paper, from markers made from the ground truth: the centroid pixel of each
instrument pile marked positive. A pile's centroid can fall outside a non-convex pile, so the
marker is the pile pixel nearest to it. A single pixel is no usable seed for either method (a
grabCut colour model of one pixel; a level set that the morphological smoothing erases at once),
so each marker is a disc around that pixel.

Each method sweeps one parameter for its PR curve:

* grabCut: the marker disc's radius (more seeded pixels, larger foreground model and region);
  pixels outside M_mayo are fixed background, the rest "probably background".
* snake: the number of iterations of the balloon-driven (outward) evolution, read from one run
  through its iteration callback at each checkpoint.

Both can run on a downscaled frame (``scale``, radii scaled with it) for speed; their masks are
scaled back with nearest-neighbour interpolation and restricted to M_mayo.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np
from skimage.segmentation import inverse_gaussian_gradient, morphological_geodesic_active_contour


def pile_seeds(pile: np.ndarray) -> np.ndarray:
    """Marker of each pile of `pile` ``(H, W) uint8``: its pixel nearest its centroid.

    Returns ``(p, 2)`` int64 ``(row, col)``, one row per pile id > 0.
    """
    seeds = []
    for pile_id in np.unique(pile[pile > 0]):
        rows, cols = np.nonzero(pile == pile_id)
        nearest = np.argmin((rows - rows.mean()) ** 2 + (cols - cols.mean()) ** 2)
        seeds.append((rows[nearest], cols[nearest]))
    return np.asarray(seeds, np.int64).reshape(-1, 2)


def _resized(image: np.ndarray, scale: float, interpolation: int) -> np.ndarray:
    if scale == 1.0:
        return image
    return cv2.resize(image, None, fx=scale, fy=scale, interpolation=interpolation)


def _full_size(mask: np.ndarray, mayo: np.ndarray) -> np.ndarray:
    height, width = mayo.shape
    full = cv2.resize(mask.astype(np.uint8), (width, height), interpolation=cv2.INTER_NEAREST)
    return (full > 0) & (mayo > 0)


def _discs(shape: tuple[int, int], seeds: np.ndarray, radius: int) -> np.ndarray:
    discs = np.zeros(shape, np.uint8)
    for row, col in seeds:
        cv2.circle(discs, (int(col), int(row)), radius, 1, thickness=cv2.FILLED)
    return discs > 0


def grabcut_sweep(
    color: np.ndarray,
    seeds: np.ndarray,
    mayo: np.ndarray,
    *,
    radii: Sequence[float],
    iterations: int,
    scale: float,
    seed: int,
) -> list[np.ndarray]:
    """grabCut masks, one per marker radius.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR
    seeds : (p, 2) int
        Marker pixels (:func:`pile_seeds`).
    mayo : (H, W) uint8
        M_mayo; outside it is fixed background.
    radii : sequence of float, keyword-only
        Marker disc radii in full-resolution pixels.
    iterations : int, keyword-only
        grabCut iterations per run.
    scale : float, keyword-only
        Working resolution relative to the frame.
    seed : int, keyword-only
        Seed of OpenCV's generator, set before each run: grabCut's k-means++ initialisation
        draws from the calling thread's generator, whose state otherwise depends on whatever ran
        before in that worker process.

    Returns
    -------
    list of (H, W) bool
    """
    small = _resized(color, scale, cv2.INTER_AREA)
    inside = _resized(mayo, scale, cv2.INTER_NEAREST) > 0
    scaled_seeds = np.floor(seeds * scale).astype(np.int64)
    masks = []
    for radius in radii:
        marker = np.where(inside, cv2.GC_PR_BGD, cv2.GC_BGD).astype(np.uint8)
        marker[_discs(inside.shape, scaled_seeds, max(1, round(radius * scale)))] = cv2.GC_FGD
        background_model = np.zeros((1, 65), np.float64)
        foreground_model = np.zeros((1, 65), np.float64)
        cv2.setRNGSeed(seed)
        cv2.grabCut(
            small,
            marker,
            None,
            background_model,
            foreground_model,
            iterations,
            cv2.GC_INIT_WITH_MASK,
        )
        masks.append(_full_size((marker == cv2.GC_FGD) | (marker == cv2.GC_PR_FGD), mayo))
    return masks


def snake_sweep(
    color: np.ndarray,
    seeds: np.ndarray,
    mayo: np.ndarray,
    *,
    checkpoints: Sequence[int],
    seed_radius: float,
    smoothing: int,
    balloon: float,
    alpha: float,
    sigma: float,
    scale: float,
) -> list[np.ndarray]:
    """Morphological geodesic active contour masks after each number of iterations in `checkpoints`.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR
        Converted to grey: the edge-stopping image is ``inverse_gaussian_gradient(gray, alpha,
        sigma)`` (``sigma`` in working-resolution pixels).
    seeds, mayo, scale
        As for :func:`grabcut_sweep`.
    checkpoints : sequence of int, keyword-only
        Increasing iteration counts at which the level set is read.
    seed_radius : float, keyword-only
        Marker disc radius (full-resolution pixels): the initial level set.
    smoothing, balloon : keyword-only
        Passed to :func:`skimage.segmentation.morphological_geodesic_active_contour`
        (``threshold="auto"``).
    alpha, sigma : float, keyword-only
        Passed to :func:`skimage.segmentation.inverse_gaussian_gradient`.

    Returns
    -------
    list of (H, W) bool
    """
    gray = cv2.cvtColor(_resized(color, scale, cv2.INTER_AREA), cv2.COLOR_BGR2GRAY)
    edges = inverse_gaussian_gradient(gray.astype(np.float64) / 255.0, alpha=alpha, sigma=sigma)
    initial = _discs(
        gray.shape, np.floor(seeds * scale).astype(np.int64), max(1, round(seed_radius * scale))
    )
    wanted = set(int(n) for n in checkpoints)
    snapshots: dict[int, np.ndarray] = {}
    done = [0]

    def record(level_set: np.ndarray) -> None:
        # Called once with the initial level set, then after every iteration.
        if done[0] in wanted:
            snapshots[done[0]] = level_set.astype(bool).copy()
        done[0] += 1

    morphological_geodesic_active_contour(
        edges,
        max(wanted),
        initial.astype(np.int8),
        smoothing=smoothing,
        threshold="auto",
        balloon=balloon,
        iter_callback=record,
    )
    return [_full_size(snapshots[int(n)], mayo) for n in checkpoints]

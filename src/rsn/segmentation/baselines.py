"""The paper's two baselines, grabCut and a snake (Figure 11), at full resolution.

Both start, as in the paper, from markers made from the ground truth: "the centroid pixel of each
instrument pile was labeled as positive". A pile's centroid can fall outside a non-convex pile,
so the marker is the pile pixel nearest to it (:func:`pile_seeds`). A single pixel is no usable
seed (a grabCut colour model of one pixel; a level set that morphological smoothing erases at
once), so the region-growing methods start from a disc around that pixel.

Each function returns one mask per operating point of its sweep, all from as few runs as the
method allows:

* :func:`grabcut_masks`: one marker radius, the mask after each iteration count in
  ``iterations`` (``GC_INIT_WITH_MASK`` for the first iteration, then ``GC_EVAL``, which continues
  from the stored colour models: the mask after k such calls is the mask of one k-iteration run);
  pixels outside M_mayo are fixed background, the rest "probably background".
* :func:`geodesic_masks` (morphological geodesic active contour, the paper's [39]) and
  :func:`chan_vese_masks` (morphological Chan-Vese): the level set after each iteration count,
  from one run through the iteration callback (:mod:`rsn.segmentation.morphological_snakes`:
  skimage's evolutions with faster curvature operators).
* :func:`parametric_masks`: the classical (Kass) snake, ``skimage.segmentation.active_contour``
  from a circle of each radius around each pile's centroid; one run per radius and pile.

Every mask is restricted to M_mayo.
"""

from __future__ import annotations

from collections.abc import Sequence

import cv2
import numpy as np
from skimage.filters import gaussian
from skimage.segmentation import active_contour, inverse_gaussian_gradient

from rsn.segmentation.morphological_snakes import chan_vese_evolution, geodesic_evolution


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


def _discs(shape: tuple[int, int], seeds: np.ndarray, radius: float) -> np.ndarray:
    discs = np.zeros(shape, np.uint8)
    for row, col in seeds:
        cv2.circle(discs, (int(col), int(row)), max(1, round(radius)), 1, thickness=cv2.FILLED)
    return discs > 0


def _gray(color: np.ndarray) -> np.ndarray:
    return cv2.cvtColor(color, cv2.COLOR_BGR2GRAY).astype(np.float64) / 255.0


def grabcut_masks(
    color: np.ndarray,
    seeds: np.ndarray,
    mayo: np.ndarray,
    *,
    radius: float,
    iterations: Sequence[int],
    seed: int,
) -> list[np.ndarray]:
    """grabCut masks from discs of `radius` at `seeds`, after each count in `iterations`.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR
    seeds : (p, 2) int
        Marker pixels (:func:`pile_seeds`), ``p >= 1``.
    mayo : (H, W) uint8
        M_mayo; outside it is fixed background.
    radius : float, keyword-only
        Marker disc radius (px), fixed foreground.
    iterations : sequence of int, keyword-only
        Increasing iteration counts (>= 1) at which the mask is read.
    seed : int, keyword-only
        Seed of OpenCV's generator, set before the run: grabCut's k-means++ initialisation
        draws from the calling thread's generator, whose state otherwise depends on whatever ran
        before in that worker process.

    Returns
    -------
    list of (H, W) bool
        One mask per entry of `iterations`.
    """
    inside = mayo > 0
    marker = np.where(inside, cv2.GC_PR_BGD, cv2.GC_BGD).astype(np.uint8)
    marker[_discs(inside.shape, seeds, radius)] = cv2.GC_FGD
    background_model = np.zeros((1, 65), np.float64)
    foreground_model = np.zeros((1, 65), np.float64)
    cv2.setRNGSeed(seed)
    wanted = sorted(set(int(n) for n in iterations))
    if wanted[0] < 1:
        raise ValueError(f"grabCut iteration counts must be >= 1, got {list(iterations)}")
    cv2.grabCut(color, marker, None, background_model, foreground_model, 1, cv2.GC_INIT_WITH_MASK)
    masks, done = {}, 1
    for count in wanted:
        if count > done:
            cv2.grabCut(
                color, marker, None, background_model, foreground_model, count - done, cv2.GC_EVAL
            )
            done = count
        masks[count] = ((marker == cv2.GC_FGD) | (marker == cv2.GC_PR_FGD)) & inside
    return [masks[int(n)] for n in iterations]


def _level_set_masks(evolve, initial: np.ndarray, checkpoints: Sequence[int], mayo: np.ndarray):
    wanted = set(int(n) for n in checkpoints)
    snapshots: dict[int, np.ndarray] = {}
    done = [0]

    def record(level_set: np.ndarray) -> None:
        # Called once with the initial level set, then after every iteration.
        if done[0] in wanted:
            snapshots[done[0]] = level_set.astype(bool) & (mayo > 0)
        done[0] += 1

    evolve(max(wanted), initial.astype(np.int8), record)
    return [snapshots[int(n)] for n in checkpoints]


def geodesic_masks(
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
) -> list[np.ndarray]:
    """Morphological geodesic active contour masks after each count in `checkpoints`.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR
        Converted to grey: the edge-stopping image is ``inverse_gaussian_gradient(gray, alpha,
        sigma)``.
    seeds, mayo
        As for :func:`grabcut_masks`.
    checkpoints : sequence of int, keyword-only
        Iteration counts at which the level set is read.
    seed_radius : float, keyword-only
        Disc radius (px) of the initial level set.
    smoothing, balloon : keyword-only
        Passed to :func:`rsn.segmentation.morphological_snakes.geodesic_evolution` (skimage's
        ``morphological_geodesic_active_contour``, ``threshold="auto"``); ``balloon > 0`` grows
        the contour.
    alpha, sigma : float, keyword-only
        Passed to :func:`skimage.segmentation.inverse_gaussian_gradient`.

    Returns
    -------
    list of (H, W) bool
    """
    edges = inverse_gaussian_gradient(_gray(color), alpha=alpha, sigma=sigma)

    def evolve(count, initial, record):
        geodesic_evolution(
            edges, initial, iterations=count, smoothing=smoothing, balloon=balloon, callback=record
        )

    initial = _discs(mayo.shape, seeds, seed_radius)
    return _level_set_masks(evolve, initial, checkpoints, mayo)


def chan_vese_masks(
    color: np.ndarray,
    seeds: np.ndarray,
    mayo: np.ndarray,
    *,
    checkpoints: Sequence[int],
    seed_radius: float,
    smoothing: int,
    lambda1: float,
    lambda2: float,
) -> list[np.ndarray]:
    """Morphological Chan-Vese masks (on grey) after each count in `checkpoints`.

    Parameters as for :func:`geodesic_masks`; `smoothing`, `lambda1` (weight of the inside
    region's fit) and `lambda2` (outside) go to
    :func:`rsn.segmentation.morphological_snakes.chan_vese_evolution` (skimage's
    ``morphological_chan_vese``).
    Chan-Vese is a two-region model: it partitions the whole image, so it is evaluated only
    inside M_mayo, like the others.
    """
    gray = _gray(color)

    def evolve(count, initial, record):
        chan_vese_evolution(
            gray,
            initial,
            iterations=count,
            smoothing=smoothing,
            lambda1=lambda1,
            lambda2=lambda2,
            callback=record,
        )

    initial = _discs(mayo.shape, seeds, seed_radius)
    return _level_set_masks(evolve, initial, checkpoints, mayo)


def parametric_masks(
    color: np.ndarray,
    centroids: np.ndarray,
    mayo: np.ndarray,
    *,
    radii: Sequence[float],
    points: int,
    sigma: float,
    alpha: float,
    beta: float,
    w_edge: float,
    gamma: float,
    max_num_iter: int,
) -> list[np.ndarray]:
    """Classical snakes from a circle of each radius around each pile's centroid.

    Parameters
    ----------
    color : (H, W, 3) uint8, BGR
        Converted to grey and smoothed with a Gaussian of `sigma` px.
    centroids : (p, 2) float
        ``(row, col)`` of each pile's centroid.
    mayo : (H, W) uint8
    radii : sequence of float, keyword-only
        Initial circle radii (px), one mask each.
    points : int, keyword-only
        Snake points per circle.
    alpha, beta, w_edge, gamma, max_num_iter : keyword-only
        Passed to :func:`skimage.segmentation.active_contour` (``w_line=0``: edges attract).

    Returns
    -------
    list of (H, W) bool
        Per radius: the union of the piles' final contours, filled, within M_mayo.
    """
    smooth = gaussian(_gray(color), sigma=sigma, preserve_range=True)
    angles = np.linspace(0, 2 * np.pi, points, endpoint=False)
    circle = np.stack([np.sin(angles), np.cos(angles)], axis=1)
    height, width = mayo.shape
    masks = []
    for radius in radii:
        filled = np.zeros(mayo.shape, np.uint8)
        for centre in np.asarray(centroids, np.float64):
            # The snake only contracts from its circle: fitting it on the circle's bounding box
            # (plus a margin) gives the same contour at a fraction of the image interpolation cost.
            reach = float(radius) + 4 * sigma + 2
            top, left = (max(0, int(c - reach)) for c in centre)
            bottom, right = (
                min(height, int(centre[0] + reach) + 1),
                min(width, int(centre[1] + reach) + 1),
            )
            contour = active_contour(
                smooth[top:bottom, left:right],
                centre - (top, left) + float(radius) * circle,
                alpha=alpha,
                beta=beta,
                w_line=0.0,
                w_edge=w_edge,
                gamma=gamma,
                max_num_iter=max_num_iter,
            )
            polygon = np.round(contour[:, ::-1] + (left, top)).astype(np.int32)
            cv2.fillPoly(filled, [polygon], 1)
        masks.append((filled > 0) & (mayo > 0))
    return masks

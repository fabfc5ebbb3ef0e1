"""Morphological snakes (Marquez-Neila, Baumela & Alvarez, PAMI 2014) on 2-D images, fast.

The evolutions of :func:`skimage.segmentation.morphological_geodesic_active_contour` and
:func:`skimage.segmentation.morphological_chan_vese`, level set for level set (a test compares
them). What differs is the curvature operators SI and IS (erosions, resp. dilations, by each of
the four 3-px line segments through a pixel, then the max, resp. min): here they are ANDs and ORs
of shifted copies of the level set, where skimage calls ``scipy.ndimage.binary_erosion`` /
``binary_dilation`` once per segment, three quarters of the snake baseline's time
(bench_segmentation).

Each run starts its smoothing cycle (SI o IS, then IS o SI, alternating) afresh. skimage keeps
that cycle in one iterator shared by every call in a process, so its result depends on the runs
before it unless each made an even number of smoothing steps (true of every config here:
``smoothing`` x the largest checkpoint is even).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

# The four line segments through a pixel, as one of their two (symmetric) offsets.
_LINES = ((1, 1), (1, 0), (1, -1), (0, 1))


def _shifted(padded: np.ndarray, row: int, col: int) -> np.ndarray:
    height, width = padded.shape[0] - 2, padded.shape[1] - 2
    return padded[1 + row : 1 + row + height, 1 + col : 1 + col + width]


def _line_extremes(level_set: np.ndarray, *, erode: bool) -> list[np.ndarray]:
    # Outside the image counts as 0, scipy's default border_value.
    padded = np.pad(level_set.astype(bool), 1)
    centre = _shifted(padded, 0, 0)
    combine = np.logical_and if erode else np.logical_or
    return [
        combine(combine(centre, _shifted(padded, r, c)), _shifted(padded, -r, -c))
        for r, c in _LINES
    ]


def _sup_inf(level_set: np.ndarray) -> np.ndarray:
    return np.logical_or.reduce(_line_extremes(level_set, erode=True)).astype(np.int8)


def _inf_sup(level_set: np.ndarray) -> np.ndarray:
    return np.logical_and.reduce(_line_extremes(level_set, erode=False)).astype(np.int8)


def _smoothing_steps() -> Callable[[np.ndarray], np.ndarray]:
    step = [0]

    def smooth(level_set: np.ndarray) -> np.ndarray:
        step[0] += 1
        if step[0] % 2:
            return _sup_inf(_inf_sup(level_set))
        return _inf_sup(_sup_inf(level_set))

    return smooth


def _square_extreme(level_set: np.ndarray, *, erode: bool) -> np.ndarray:
    # The 3 x 3 square's erosion or dilation, outside the image counting as 0.
    padded = np.pad(level_set.astype(bool), 1)
    combine = np.logical_and if erode else np.logical_or
    return combine.reduce([_shifted(padded, r, c) for r in (-1, 0, 1) for c in (-1, 0, 1)])


def geodesic_evolution(
    edges: np.ndarray,
    initial: np.ndarray,
    *,
    iterations: int,
    smoothing: int,
    balloon: float,
    callback: Callable[[np.ndarray], None],
) -> np.ndarray:
    """Morphological geodesic active contour (skimage's, ``threshold="auto"``).

    Parameters
    ----------
    edges : (H, W) float64
        Edge-stopping image (small on edges), e.g. ``inverse_gaussian_gradient``.
    initial : (H, W)
        Initial level set (nonzero = inside).
    iterations, smoothing : int, keyword-only
        Evolution steps; curvature smoothing steps per evolution step.
    balloon : float, keyword-only
        > 0 grows the contour where `edges` exceeds its 40th percentile / ``|balloon|``,
        < 0 shrinks it, 0 no balloon force.
    callback : callable, keyword-only
        Called with the ``(H, W) int8`` level set first, then after every step.

    Returns
    -------
    (H, W) int8
        The final level set.
    """
    threshold = np.percentile(edges, 40)
    edge_gradient = np.gradient(edges)
    if balloon != 0:
        balloon_region = edges > threshold / np.abs(balloon)
    smooth = _smoothing_steps()
    level_set = np.int8(initial > 0)
    callback(level_set)
    for _ in range(iterations):
        if balloon != 0:
            grown = _square_extreme(level_set, erode=balloon < 0)
            level_set[balloon_region] = grown[balloon_region]
        attachment = np.zeros_like(edges)
        for edge_axis, level_axis in zip(edge_gradient, np.gradient(level_set), strict=True):
            attachment += edge_axis * level_axis
        level_set[attachment > 0] = 1
        level_set[attachment < 0] = 0
        for _ in range(smoothing):
            level_set = smooth(level_set)
        callback(level_set)
    return level_set


def chan_vese_evolution(
    image: np.ndarray,
    initial: np.ndarray,
    *,
    iterations: int,
    smoothing: int,
    lambda1: float,
    lambda2: float,
    callback: Callable[[np.ndarray], None],
) -> np.ndarray:
    """Morphological Chan-Vese, active contours without edges (skimage's).

    Parameters
    ----------
    image : (H, W) float64
    initial : (H, W)
        Initial level set (nonzero = inside).
    iterations, smoothing : int, keyword-only
        As for :func:`geodesic_evolution`.
    lambda1, lambda2 : float, keyword-only
        Weights of the inside and the outside region's fit.
    callback : callable, keyword-only
        Called with the ``(H, W) int8`` level set first, then after every step.

    Returns
    -------
    (H, W) int8
        The final level set.
    """
    smooth = _smoothing_steps()
    level_set = np.int8(initial > 0)
    callback(level_set)
    for _ in range(iterations):
        outside_mean = (image * (1 - level_set)).sum() / float((1 - level_set).sum() + 1e-8)
        inside_mean = (image * level_set).sum() / float(level_set.sum() + 1e-8)
        boundary = np.abs(np.gradient(level_set)).sum(0)
        attachment = boundary * (
            lambda1 * (image - inside_mean) ** 2 - lambda2 * (image - outside_mean) ** 2
        )
        level_set[attachment < 0] = 1
        level_set[attachment > 0] = 0
        for _ in range(smoothing):
            level_set = smooth(level_set)
        callback(level_set)
    return level_set

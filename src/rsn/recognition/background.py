"""Foreground of a pad image from a Gaussian-mixture background model of the empty pad.

The paper records a frame of the empty pad, builds OpenCV's Gaussian-mixture background model
(Zivkovic and van der Heijden, its reference [29]) from it and subtracts it from the frame that
holds the instrument. The dataset has no empty-pad frame, so one is reconstructed from the
image itself: the pad around the instrument. A ring just inside the image border (``ring_px``
wide, ``inset_px`` in) is pad in almost every image; a quadratic illumination field is fitted
to it per channel (robustly: ring pixels far from the first fit, such as an instrument touching
the border, are dropped and the field refitted). That smooth field is the empty-pad frame
``I_{t-1}``; the model learns it as its single frame, with the robust spread of the ring's
inliers about the field as the initial variance (the pad's wrinkles and noise). The
reconstruction uses nothing but colours relative to the image's own border, so it never sees
the image's size or aspect ratio. On the robot the model would be built once per pad, from a
real empty frame; here it is built per image (see ``bench/bench_recognition.py`` for both
costs).
"""

from __future__ import annotations

import cv2
import numpy as np

# OpenCV clamps the mixture's variances to this range (its defaults); the initial variance too.
_VAR_MIN, _VAR_MAX = 4.0, 75.0
# Ring pixels farther than this many robust standard deviations from the first fit are outliers.
_OUTLIER_SIGMAS = 3.0
# Median absolute deviation to standard deviation, for Gaussian noise.
_MAD_TO_SIGMA = 1.4826


def empty_pad_frame(image: np.ndarray, *, ring_px: int, inset_px: int) -> tuple[np.ndarray, float]:
    """Reconstruct the empty pad behind `image` from its border ring.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image with an instrument.
    ring_px : int, keyword-only
        Width of the border ring taken as pad.
    inset_px : int, keyword-only
        The ring starts this far inside the border: the outermost pixels of many images are a
        dark line (the pad's edge, the camera's vignetting), which would bend the fit.

    Returns
    -------
    frame : (H, W, 3) uint8
        The quadratic illumination field fitted to the ring's inlier pixels.
    variance : float
        Mean per-channel robust variance of the inliers about the field (grey levels squared).
    """
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    height, width = image.shape[:2]
    outer = inset_px + ring_px
    if ring_px < 1 or inset_px < 0 or 2 * outer >= min(height, width):
        raise ValueError(
            f"ring_px={ring_px}, inset_px={inset_px} do not fit a {height}x{width} image"
        )
    ring = np.zeros((height, width), bool)
    ring[inset_px : height - inset_px, inset_px : width - inset_px] = True
    ring[outer:-outer, outer:-outer] = False
    ys, xs = np.nonzero(ring)
    design = _quadratic_design(xs, ys, width, height)
    colours = image[ys, xs].astype(np.float64)
    coefficients, residual = _fit(design, colours)
    distance = np.linalg.norm(residual, axis=1)
    spread = _MAD_TO_SIGMA * np.median(distance) + 1e-6
    inliers = distance <= _OUTLIER_SIGMAS * spread
    coefficients, residual = _fit(design[inliers], colours[inliers])
    u = _unit(np.arange(width), width)[None, :, None]
    v = _unit(np.arange(height), height)[:, None, None]
    c = coefficients[:, None, None, :]
    field = c[0] + c[1] * u + c[2] * v + c[3] * u * u + c[4] * u * v + c[5] * v * v
    frame = np.clip(np.rint(field), 0, 255).astype(np.uint8)
    # A robust spread (median absolute residual): the ring's few odd pixels (a corner of fill
    # left by a rotation, a speck) must not move the threshold, or cropping the border would.
    sigma = _MAD_TO_SIGMA * np.median(np.abs(residual), axis=0)
    return frame, float(np.mean(sigma**2))


def fit_background(
    image: np.ndarray, *, ring_px: int, inset_px: int, var_threshold: float
) -> cv2.BackgroundSubtractorMOG2:
    """The Gaussian-mixture background model of the empty pad behind `image`.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image with an instrument.
    ring_px, inset_px : int, keyword-only
        Border ring taken as pad (see :func:`empty_pad_frame`).
    var_threshold : float, keyword-only
        MOG2's squared Mahalanobis distance beyond which a pixel is foreground.

    Returns
    -------
    cv2.BackgroundSubtractorMOG2
        Trained on the reconstructed empty frame only; apply it with ``learningRate=0``.

    Notes
    -----
    MOG2's shadow detection is off: it takes a pixel of the pad's chromaticity that is darker
    than the pad for shadow, and that is exactly what the instruments' grey steel parts look like
    (they would be cut out of the foreground); the pad's own shadows are faint.
    """
    frame, variance = empty_pad_frame(image, ring_px=ring_px, inset_px=inset_px)
    model = cv2.createBackgroundSubtractorMOG2(
        history=1, varThreshold=var_threshold, detectShadows=False
    )
    # Learnt from one frame, every pixel's mixture holds a single Gaussian: one component gives
    # the same masks as OpenCV's five at half the cost per frame.
    model.setNMixtures(1)
    model.setVarInit(float(np.clip(variance, _VAR_MIN, _VAR_MAX)))
    model.apply(frame, learningRate=1.0)
    return model


def foreground_mask(
    model: cv2.BackgroundSubtractorMOG2, image: np.ndarray, *, smooth_px: int
) -> np.ndarray:
    """Foreground of `image` under the background `model`.

    Parameters
    ----------
    model : cv2.BackgroundSubtractorMOG2
        From :func:`fit_background` (its frame size must be the image's).
    image : (H, W, 3) uint8
        BGR pad image.
    smooth_px : int, keyword-only
        Side of the square structuring element: a closing bridges the instrument's thin, shiny
        parts, then an opening removes speckle of the pad's texture.

    Returns
    -------
    (H, W) uint8
        255 on the foreground, 0 elsewhere.
    """
    mask = model.apply(image, learningRate=0.0)
    if smooth_px > 1:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (smooth_px, smooth_px))
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    return mask


def _unit(coordinate: np.ndarray, size: int) -> np.ndarray:
    # Pixel coordinates mapped onto [-1, 1], so the fit is conditioned alike at any size.
    return coordinate * (2.0 / max(size - 1, 1)) - 1.0


def _quadratic_design(xs: np.ndarray, ys: np.ndarray, width: int, height: int) -> np.ndarray:
    u, v = _unit(xs, width), _unit(ys, height)
    return np.stack([np.ones_like(u), u, v, u * u, u * v, v * v], axis=1)


def _fit(design: np.ndarray, colours: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    # Normal equations: the 6x6 system is well conditioned on [-1, 1] coordinates, and LAPACK's
    # least-squares driver costs milliseconds of thread start-up on this tiny problem.
    coefficients = np.linalg.solve(design.T @ design, design.T @ colours)
    return coefficients, colours - design @ coefficients

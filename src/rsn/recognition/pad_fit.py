"""The empty pad behind a pad image, reconstructed from the image itself (no empty frame).

Two reconstructions of the pad's illumination as a quadratic field per channel:

* :func:`empty_pad_frame` fits it to a ring just inside the image border (``ring_px`` wide,
  ``inset_px`` in), robustly (ring pixels far from the first fit, such as an instrument
  touching the border, are dropped and the field refitted). It needs the dataset's own crop:
  a border that is not real pad (padding, a wider framing) breaks it;
* :func:`robust_pad_frame` fits it to the whole image, refitting on the pixels close to the
  previous fit: the instrument is a minority of the image and drops out, wherever it lies.

A smooth field cannot follow a cast shadow's edge. :func:`pad_light` is a piecewise one: a
large median filter of the image, which keeps a straight step or ramp of the light where it
is (the median of a step is the step) and drops the thin instrument (a minority of every
window it lies in; or left out of it, where its colour gives it away); :func:`unexplained`
measures how much of it the smooth field misses, :func:`full_light` enlarges it and
:func:`under_light` divides the image by it.
:func:`chroma_reference` and :func:`chroma_distortion` measure a pixel's chromaticity against
the pad's, which no shadow changes.

:func:`content_box` finds the rows and columns of padding at an image's border (a replicated
border line or a flat fill), which carry no picture.

Each returns the field as an ``(H, W, 3)`` uint8 frame and the robust variance of the inliers
about it (the pad's wrinkles and noise), the initial variance of the background model.
"""

from __future__ import annotations

import cv2
import numpy as np

# Ring pixels farther than this many robust standard deviations from the first fit are outliers.
_OUTLIER_SIGMAS = 3.0
# Median absolute deviation to standard deviation, for Gaussian noise.
_MAD_TO_SIGMA = 1.4826
# The relit pad's grey (:func:`under_light`): near the real pad's (210-225 in the data set), and
# below 255 so that steel up to 1.27 times as bright as the pad is not clipped.
RELIT_LEVEL = 200.0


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
    # A robust spread (median absolute residual): the ring's few odd pixels (a corner of fill
    # left by a rotation, a speck) must not move the threshold, or cropping the border would.
    return _field(coefficients, width, height), _robust_variance(residual)


def robust_pad_frame(
    image: np.ndarray, *, step_px: int, outlier_sigmas: float, iterations: int
) -> tuple[np.ndarray, float]:
    """Reconstruct the empty pad behind `image` from the whole image, the instrument excluded.

    A quadratic illumination field is fitted per channel to a grid of pixels (every
    `step_px`-th of each row and column) over the whole image, then refitted `iterations` times
    on the pixels within `outlier_sigmas` robust standard deviations of the previous fit: the
    instrument, its shadow and the pad's dark edge are a minority of the image and drop out.
    Unlike the border ring of :func:`empty_pad_frame`, nothing here assumes where the pad is.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image with an instrument.
    step_px : int, keyword-only
        Grid step of the fit (4: 1/16 of the pixels; the field is smooth).
    outlier_sigmas : float, keyword-only
    iterations : int, keyword-only

    Returns
    -------
    frame : (H, W, 3) uint8
        The fitted field.
    variance : float
        Mean per-channel robust variance of the inliers about the field.
    """
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    if step_px < 1 or iterations < 1 or outlier_sigmas <= 0:
        raise ValueError(
            f"step_px={step_px}, iterations={iterations}, outlier_sigmas={outlier_sigmas}: "
            "each must be positive"
        )
    height, width = image.shape[:2]
    ys, xs = np.mgrid[step_px // 2 : height - 1 : step_px, step_px // 2 : width - 1 : step_px]
    ys, xs = ys.ravel(), xs.ravel()
    design = _quadratic_design(xs, ys, width, height)
    colours = image[ys, xs].astype(np.float64)
    inliers = np.ones(len(ys), bool)
    for _ in range(iterations + 1):
        coefficients, _ = _fit(design[inliers], colours[inliers])
        residual = colours - design @ coefficients
        distance = np.linalg.norm(residual, axis=1)
        spread = _MAD_TO_SIGMA * np.median(distance[inliers]) + 1e-6
        inliers = distance <= outlier_sigmas * spread
    return _field(coefficients, width, height), _robust_variance(residual[inliers])


def pad_light(
    image: np.ndarray,
    *,
    window_px: int,
    scale: int,
    exclude: np.ndarray | None = None,
    shrunk: np.ndarray | None = None,
) -> np.ndarray:
    """The pad's light behind `image`, shadow edges kept: a `window_px` median, shrunk.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image with an instrument.
    window_px : int, keyword-only
        Side of the median's window in the image's pixels. Wider than twice the instrument's
        widest part (the median must see more pad than steel), narrower than the shadows.
    scale : int, keyword-only
        The median runs on the image shrunk by this factor (area-averaged): the cost falls by
        `scale` squared.
    exclude : (H, W) uint8 or bool, optional, keyword-only
        Pixels known not to be pad (nonzero; the instrument by its colour,
        :func:`chroma_distortion`): left out of the median (the shrunk pixels at least half
        theirs), so the instrument's dark steel no longer tips the median of a window near a
        shadow edge. Left out means a checkerboard of 0 and 255 in their place (half below,
        half above any pad value), which leaves the median of the pad pixels.
    shrunk : (H // scale, W // scale, 3) uint8, optional, keyword-only
        :func:`shrink` of `image` by `scale`, when the caller has it (the same light, one
        resize fewer).

    Returns
    -------
    (H // scale, W // scale, 3) uint8
        The light at the shrunk size (at least 1 x 1).
    """
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    if scale < 1 or window_px < 3 * scale:
        raise ValueError(
            f"window_px={window_px}, scale={scale}: need scale >= 1 and window_px >= 3 * scale"
        )
    small = shrink(image, scale) if shrunk is None else shrunk
    size = (small.shape[1], small.shape[0])
    if exclude is not None:
        # A median over the pad's pixels only: each shrunk pixel at least half excluded is
        # set to 0 or 255 in a checkerboard, as many below every pad value as above it, so
        # the window's median is (to a pixel either way) the median of its pad pixels.
        touched = cv2.resize((exclude > 0).astype(np.uint8), size, interpolation=cv2.INTER_AREA)
        ys, xs = np.nonzero(touched)
        if len(ys):
            small = small.copy()
            small[ys, xs] = np.where((ys + xs) % 2 == 0, 0, 255).astype(np.uint8)[:, None]
    # OpenCV's median takes an odd side; on uint8 it is the constant-time histogram filter.
    return cv2.medianBlur(small, 2 * (window_px // (2 * scale)) + 1)


def shrink(image: np.ndarray, scale: int) -> np.ndarray:
    """`image` shrunk `scale` times (area-averaged), at least 1 x 1: :func:`pad_light`'s
    picture."""
    height, width = image.shape[:2]
    size = (max(width // scale, 1), max(height // scale, 1))
    return cv2.resize(image, size, interpolation=cv2.INTER_AREA)


def unexplained(light: np.ndarray, frame: np.ndarray, *, tolerance: float) -> float:
    """Share of the pad whose `light` (:func:`pad_light`) the smooth `frame` misses by more
    than `tolerance` (a fraction of the frame, in any channel): a cast shadow's area.

    Parameters
    ----------
    light : (h, w, 3) uint8
    frame : (H, W, 3) uint8
        The quadratic field (:func:`robust_pad_frame`), shrunk to `light`'s size here.
    tolerance : float, keyword-only

    Returns
    -------
    float
        In [0, 1].
    """
    if tolerance <= 0:
        raise ValueError(f"tolerance={tolerance} must be positive")
    height, width = light.shape[:2]
    field = cv2.resize(frame, (width, height), interpolation=cv2.INTER_AREA).astype(np.float32)
    ratio = light.astype(np.float32) / np.maximum(field, 1.0)
    return float(np.mean(np.abs(ratio - 1.0).max(axis=2) > tolerance))


def chroma_reference(image: np.ndarray, *, step_px: int) -> tuple[np.ndarray, np.ndarray]:
    """The pad's chromaticity and its robust spread, from a grid of `image`'s pixels.

    Chromaticity is ``(log (B + 1) / (G + 1), log (R + 1) / (G + 1))``: a cast shadow, a
    gradient or an exposure multiplies the three channels by one gain and leaves it unchanged.
    The pad is the majority of the image, so the median is the pad's and the median absolute
    deviation its wrinkles' and noise's.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image (denoised).
    step_px : int, keyword-only
        Every `step_px`-th pixel of each row and column is read (as :func:`robust_pad_frame`).

    Returns
    -------
    centre : (2,) float32
        The pad's chromaticity.
    spread : (2,) float32
        Its robust standard deviation per coordinate (at least 1e-3).
    """
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    return _chroma_reference(_log_chroma(image), step_px)


def chroma_fit(image: np.ndarray, *, step_px: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`chroma_reference` of `image` and :func:`chroma_distortion` of `image` against
    it, from one table lookup of the picture (the same values as the two calls).

    Returns
    -------
    centre, spread : (2,) float32
    distortion : (H, W) float32
    """
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    chroma = _log_chroma(image)
    centre, spread = _chroma_reference(chroma, step_px)
    return centre, spread, _chroma_distortion(chroma, centre, spread)


def _chroma_reference(chroma: np.ndarray, step_px: int) -> tuple[np.ndarray, np.ndarray]:
    # chroma_reference of a picture's (H, W, 2) _log_chroma (the caller keeps it for
    # chroma_distortion: one table lookup of the picture, not two).
    offset = step_px // 2
    grid = chroma[offset::step_px, offset::step_px].reshape(-1, 2)
    centre = np.median(grid, axis=0)
    spread = _MAD_TO_SIGMA * np.median(np.abs(grid - centre), axis=0)
    return centre.astype(np.float32), np.maximum(spread, 1e-3).astype(np.float32)


def chroma_distortion(image: np.ndarray, centre: np.ndarray, spread: np.ndarray) -> np.ndarray:
    """How far each pixel's chromaticity lies from the pad's, in robust standard deviations.

    A shadowed or unevenly lit pad keeps the pad's chromaticity (distortion of the order of
    1); the instruments' yellowish or grey steel on the bluish pad does not. The distortion
    cannot see a steel part of the pad's own hue, nor tell a shadow from dark steel: it is
    evidence beside the brightness, not a mask.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR image (denoised).
    centre, spread : (2,) float32
        :func:`chroma_reference`.

    Returns
    -------
    (H, W) float32
        The Euclidean norm of the standardised chromaticity difference (>= 0).
    """
    return _chroma_distortion(_log_chroma(image), centre, spread)


def _chroma_distortion(chroma: np.ndarray, centre: np.ndarray, spread: np.ndarray) -> np.ndarray:
    # chroma_distortion of a picture's (H, W, 2) _log_chroma.
    first = (chroma[..., 0] - centre[0]) * (1.0 / spread[0])
    second = (chroma[..., 1] - centre[1]) * (1.0 / spread[1])
    return cv2.magnitude(first, second)


# log(v + 1) of every grey level, for cv2.LUT (a table lookup costs a fifth of np.log).
_LOG1P = np.log(np.arange(256, dtype=np.float32) + 1.0).reshape(1, 256)


def _log_chroma(image: np.ndarray) -> np.ndarray:
    # (..., 2) float32: log((B + 1) / (G + 1)), log((R + 1) / (G + 1)).
    blue, green, red = cv2.split(cv2.LUT(np.ascontiguousarray(image), _LOG1P))
    return cv2.merge([blue - green, red - green])


def under_light(image: np.ndarray, light: np.ndarray) -> np.ndarray:
    """`image` under uniform light: divided by its full-size `light` (:func:`full_light`),
    times ``RELIT_LEVEL``; (H, W, 3) uint8, saturated at 255.

    Per channel, the pad becomes grey ``RELIT_LEVEL`` whatever its light and colour, and the
    steel its reflectance ratio to the pad times that, so a shadow, an exposure or a colour
    shift of the lamp leaves the relit image unchanged.
    """
    return cv2.divide(image, np.maximum(light, 1), scale=RELIT_LEVEL)


def full_light(
    image: np.ndarray, light: np.ndarray, *, steel: np.ndarray | None = None
) -> np.ndarray:
    """The shrunk `light` (:func:`pad_light`) of `image` at `image`'s size, its edges kept.

    Parameters
    ----------
    image : (H, W, 3) uint8
        The picture whose colours choose the light at a shadow edge (below).
    light : (h, w, 3) uint8
    steel : (H, W) bool or uint8, optional, keyword-only
        Pixels known to be steel (nonzero; by their chromaticity): they take the bilinear
        light, never the edge-aware choice, which is made by a pixel's own colour.

    Returns
    -------
    (H, W, 3) uint8
    """
    height, width = image.shape[:2]
    # Enlarged bilinearly, a step of the light becomes a ramp `scale` px wide, and the relit
    # pad a bright and a dark line along every shadow edge. Edge-aware enlargement: each pixel
    # takes, of the bilinear light and those of the light's 3x3 minimum and maximum (the
    # shadow's and the lit side's, pushed one shrunk pixel across the edge), the one nearest
    # its own colour. Away from edges the three differ by the pad's texture only.
    kernel = np.ones((3, 3), np.uint8)
    candidates = [
        cv2.resize(field, (width, height), interpolation=cv2.INTER_LINEAR)
        for field in (light, cv2.erode(light, kernel), cv2.dilate(light, kernel))
    ]
    # The misfit is the L1 colour distance (summed in uint16: a uint8 sum would saturate);
    # OpenCV's absdiff, channel sum and masked copies cost a quarter of the same in NumPy.
    summed = np.ones((1, 3), np.float32)
    colours = image.astype(np.uint16)
    bilinear, darker, lighter = (
        cv2.transform(cv2.absdiff(colours, c.astype(np.uint16)), summed) for c in candidates
    )
    enlarged = candidates[0].copy()
    cv2.copyTo(candidates[1], cv2.compare(darker, bilinear, cv2.CMP_LT), enlarged)
    nearest = cv2.min(bilinear, darker)
    cv2.copyTo(candidates[2], cv2.compare(lighter, nearest, cv2.CMP_LT), enlarged)
    if steel is not None:
        # The nearest colour is the light's on the pad only: steel darker than the pad would
        # take the darker light (and come out relit pad-bright), so it takes the bilinear one.
        cv2.copyTo(candidates[0], (steel > 0).astype(np.uint8), enlarged)
    return enlarged


def light_edges(light: np.ndarray, *, tolerance: float, size_hw: tuple[int, int]) -> np.ndarray:
    """Where the shrunk `light` (:func:`pad_light`) has an edge, at the full size `size_hw`.

    A pixel is on an edge when the light's 3x3 maximum and minimum (grey, the channels' mean)
    around its shrunk pixel differ by more than `tolerance` of the maximum: a shadow's border,
    the width of a shrunk pixel either side of it.

    Parameters
    ----------
    light : (h, w, 3) uint8
    tolerance : float, keyword-only
        A fraction of the brightest light (> 0).
    size_hw : (int, int), keyword-only
        The full picture's ``(H, W)``.

    Returns
    -------
    (H, W) bool
    """
    if tolerance <= 0:
        raise ValueError(f"tolerance={tolerance} must be positive")
    # On the channels' sums (exact in float32), three times the grey.
    kernel = np.ones((3, 3), np.uint8)
    summed = np.ones((1, 3), np.float32)
    darkest = cv2.transform(cv2.erode(light, kernel).astype(np.float32), summed)
    brightest = cv2.transform(cv2.dilate(light, kernel).astype(np.float32), summed)
    edges = cv2.compare(brightest - darkest, tolerance * np.maximum(brightest, 3.0), cv2.CMP_GT)
    height, width = size_hw
    return cv2.resize(edges, (width, height), interpolation=cv2.INTER_NEAREST) > 0


def _robust_variance(residual: np.ndarray) -> float:
    sigma = _MAD_TO_SIGMA * np.median(np.abs(residual), axis=0)
    return float(np.mean(sigma**2))


def _field(coefficients: np.ndarray, width: int, height: int) -> np.ndarray:
    # c0 + c1 u + c3 u^2 + v (c2 + c4 u) + c5 v^2: a row, a slope and a column, so the full
    # (H, W, 3) frame costs one multiply and two adds.
    u = _unit(np.arange(width), width)[:, None]
    v = _unit(np.arange(height), height)[:, None]
    c = coefficients
    row = c[0] + c[1] * u + c[3] * u * u
    slope = c[2] + c[4] * u
    column = c[5] * v * v
    field = v[:, None, :] * slope[None, :, :]
    field += row[None, :, :]
    field += column[:, None, :]
    np.rint(field, out=field)
    np.clip(field, 0, 255, out=field)
    return field.astype(np.uint8)


def content_box(image: np.ndarray, *, max_fraction: float = 0.25) -> tuple[int, int, int, int]:
    """``(top, bottom, left, right)``: `image` without the padding along its border.

    A border row (column) is padding when it equals its inner neighbour in every pixel and
    channel (a replicated border) or holds a single colour (a flat fill); real pad differs by
    noise from one line to the next. At most `max_fraction` of each side is taken.

    Parameters
    ----------
    image : (H, W, 3) uint8
    max_fraction : float, keyword-only

    Returns
    -------
    (int, int, int, int)
        ``image[top:bottom, left:right]`` is the picture.
    """
    height, width = image.shape[:2]
    columns = image.transpose(1, 0, 2)
    top = _leading_padding(image, int(max_fraction * height))
    bottom = _leading_padding(image[::-1], int(max_fraction * height))
    left = _leading_padding(columns, int(max_fraction * width))
    right = _leading_padding(columns[::-1], int(max_fraction * width))
    return top, height - bottom, left, width - right


def _leading_padding(lines: np.ndarray, limit: int) -> int:
    # Lines 0..n-1 (axis 0) are padding when each equals the next (replicated up to the first
    # real line, which is kept) or, for a flat fill, holds one colour. Line by line: a real
    # image stops at the first comparison.
    n = 0
    while n < limit and np.array_equal(lines[n], lines[n + 1]):
        n += 1
    while n < limit and (lines[n] == lines[n, :1]).all():
        n += 1
    return n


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

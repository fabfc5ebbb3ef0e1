"""What a depth image says about the camera that took it: noise, blur, steel, holes, JPEG.

The statistics are measured the same way on the dataset's Kinect images and on the rig's
synthetic ones (:mod:`rsn.grasp.perception.depth_model`), so that the second can be fitted to the
first. Every image is a *height* image in 8-bit levels, larger = nearer the camera (the rig's
convention; the dataset's ``depth_N.jpg`` code distance, so :func:`real_height_levels` turns them
over), with 0 for a pixel without a reading. Regions:

* ``tray``: bare tray, away from every instrument (and, on the real images, from the towels,
  which are no instrument but stand out of the tray: :func:`real_regions`);
* ``piles``: one boolean mask per instrument pile.

Per image (:func:`measure`):

``patch_noise``
    Median over ``patch`` x ``patch`` tray patches of the residual standard deviation of a
    least-squares plane (levels): the noise a plane fit sees, the quantity OLG's normal
    estimate over its 6 mm patch suffers.
``pixel_noise``
    Standard deviation of the second difference ``d[i-1] - 2 d[i] + d[i+1]`` along
    rows and columns on the tray, divided by ``sqrt(6)`` (white noise of std s gives s):
    the pixel-to-pixel part of the noise.
``autocorrelation_1`` .. ``_4``
    Autocorrelation of the plane residual at lags 1-4 px (rows and columns, averaged over
    ``2 patch`` patches): zero for white noise, near one for noise correlated over many px.
``edge_rise_depth`` / ``edge_rise_colour``
    Median 10-90 % rise (px) of the depth (and grey) profiles across the piles' boundaries,
    over the profiles whose step exceeds ``min_step`` times the image's patch noise (depth)
    or ``min_step_grey`` grey levels (colour); NaN without colour.
``standout_isolated`` / ``standout_isolated_spread`` / ``standout_isolated_peak``
    Over the image's *isolated* piles (one or two flat instruments: the dataset's scalpel
    and retractor piles), the median of the pile's median height above the tray ring around
    it, of its interquartile range and of its 90th percentile (levels): how far thin steel
    stands out of the tray.
    Heights are taken above the least-squares plane through the ring, so that a camera that
    looks at the tray a little askew does not count as spread.
``standout_pile``
    The same median over the other piles (packs of hemostats, scissors, Babcock forceps).
``invalid_instrument`` / ``invalid_tray``
    Share of zero (no reading) pixels on the piles and on the tray.
``invalid_edge_share``
    Of the piles' zero pixels, the share within ``edge_px`` of the pile's boundary (the spatial
    pattern: near 1 when holes follow the edges, near the edge band's area share when random).

:func:`jpeg_quality` estimates the IJG quality a JPEG file was written at from its quantisation
table.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import cv2
import numpy as np
from PIL import Image

STATISTICS: tuple[str, ...] = (
    "patch_noise",
    "pixel_noise",
    "autocorrelation_1",
    "autocorrelation_2",
    "autocorrelation_3",
    "autocorrelation_4",
    "edge_rise_depth",
    "edge_rise_colour",
    "standout_isolated",
    "standout_isolated_spread",
    "standout_isolated_peak",
    "standout_pile",
    "invalid_instrument",
    "invalid_tray",
    "invalid_edge_share",
)
LAGS = (1, 2, 3, 4)
_CORRELATIONS = tuple(f"autocorrelation_{lag}" for lag in LAGS)
# The IJG (libjpeg) standard luminance table, which quality q scales (jcparam.c).
_IJG_LUMINANCE = np.array(
    [16, 11, 10, 16, 24, 40, 51, 61, 12, 12, 14, 19, 26, 58, 60, 55]
    + [14, 13, 16, 24, 40, 57, 69, 56, 14, 17, 22, 29, 51, 87, 80, 62]
    + [18, 22, 37, 56, 68, 109, 103, 77, 24, 35, 55, 64, 81, 104, 113, 92]
    + [49, 64, 78, 87, 103, 121, 120, 101, 72, 92, 95, 98, 112, 100, 103, 99]
)


@dataclass(frozen=True)
class Settings:
    """How the statistics are measured (``grasp.depth_model.measure``).

    Attributes
    ----------
    patch : int
        Side of the plane-fit patches, px.
    edge_profile_px : int
        Half-length of the profiles across a pile boundary, px.
    edge_spacing_px : int
        Boundary points between two profiles.
    min_step : float
        A depth profile counts when its step exceeds this many patch-noise std.
    min_step_grey : float
        A colour profile counts when its step exceeds this many grey levels.
    ring_px : tuple of int
        Inner and outer distance (px) of the tray ring a pile's standout is measured against.
    edge_px : int
        Width of the boundary band of :data:`invalid_edge_share`.
    """

    patch: int
    edge_profile_px: int
    edge_spacing_px: int
    min_step: float
    min_step_grey: float
    ring_px: tuple[int, int]
    edge_px: int

    @classmethod
    def from_config(cls, cfg) -> Settings:
        """From the ``grasp.depth_model.measure`` mapping."""
        return cls(
            patch=int(cfg["patch"]),
            edge_profile_px=int(cfg["edge_profile_px"]),
            edge_spacing_px=int(cfg["edge_spacing_px"]),
            min_step=float(cfg["min_step"]),
            min_step_grey=float(cfg["min_step_grey"]),
            ring_px=(int(cfg["ring_px"][0]), int(cfg["ring_px"][1])),
            edge_px=int(cfg["edge_px"]),
        )


def real_height_levels(depth: np.ndarray) -> np.ndarray:
    """The dataset's ``depth_N.jpg`` ``(H, W) uint8`` (distance: darker = nearer) as a height
    image ``(H, W) uint8`` (larger = nearer), keeping 0 for no reading."""
    depth = np.asarray(depth, dtype=np.uint8)
    return np.where(depth > 0, 256 - depth.astype(np.int16), 0).clip(0, 255).astype(np.uint8)


def real_regions(
    height: np.ndarray,
    mayo: np.ndarray,
    piles: list[tuple[np.ndarray, bool]],
    *,
    margin_px: int,
    tray_band: float,
    smooth_px: int,
) -> np.ndarray:
    """The bare-tray mask ``(H, W) bool`` of a dataset image.

    The mayo mask eroded by `margin_px`, less every pile grown by `margin_px`, less what
    stands more than `tray_band` levels off the tray's smooth surface (a median filter of
    `smooth_px` px over the candidate pixels, the unlabelled towels' and drapes' folds).
    """
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * margin_px + 1,) * 2)
    tray = cv2.erode((mayo > 0).astype(np.uint8), kernel) > 0
    for pile, _ in piles:
        tray &= ~(cv2.dilate(pile.astype(np.uint8), kernel) > 0)
    tray &= height > 0
    surface = _tray_surface(height, tray, smooth_px)
    tray &= np.abs(height.astype(float) - surface) <= tray_band
    return tray


def _tray_surface(height: np.ndarray, tray: np.ndarray, smooth_px: int) -> np.ndarray:
    # The tray's large-scale surface: the candidate pixels' median over a wide window, the
    # others filled from it by normalised convolution (so a towel does not drag it up).
    small = 4
    h, w = height.shape
    values = cv2.resize(np.where(tray, height, 0).astype(np.float32), (w // small, h // small))
    weight = cv2.resize(tray.astype(np.float32), (w // small, h // small))
    size = max(3, smooth_px // small) | 1
    blurred = cv2.blur(values, (size, size))
    norm = cv2.blur(weight, (size, size))
    surface = np.where(norm > 1e-3, blurred / np.maximum(norm, 1e-3), np.nan)
    surface = np.where(np.isnan(surface), np.nanmedian(surface), surface)
    return cv2.resize(surface.astype(np.float32), (w, h), interpolation=cv2.INTER_LINEAR)


def measure(
    height: np.ndarray,
    tray: np.ndarray,
    piles: list[tuple[np.ndarray, bool]],
    settings: Settings,
    *,
    colour: np.ndarray | None = None,
    wanted: frozenset[str] | None = None,
) -> tuple[dict[str, float], np.ndarray]:
    """The statistics of one height image (module doc).

    Parameters
    ----------
    height : (H, W) uint8
        Height levels, larger = nearer, 0 = no reading.
    tray : (H, W) bool
        Bare tray.
    piles : list of ((H, W) bool, bool)
        One mask per pile and whether the pile is isolated (module doc).
    settings : Settings
    colour : (H, W, 3) uint8 BGR, optional, keyword-only
        The colour image of the same view, for ``edge_rise_colour``.
    wanted : frozenset of str, optional, keyword-only
        Skip the edge rises, and the tray patches when neither they nor the noise statistics
        are wanted (they cost most); what is skipped is NaN. None measures everything.

    Returns
    -------
    statistics : dict
        :data:`STATISTICS` to float (NaN where nothing could be measured).
    patch_noise : (P,) float64
        The residual std of every tray patch (the distribution behind ``patch_noise``).

    Raises
    ------
    ValueError
        When the tray has no complete patch.
    """
    height = np.asarray(height)
    level = height.astype(float)
    valid_tray = tray & (height > 0)
    want = frozenset(STATISTICS) if wanted is None else wanted
    stats = dict.fromkeys(STATISTICS, float("nan"))
    residual_std = np.zeros(0)
    if want & {"edge_rise_depth", "patch_noise", "pixel_noise", *_CORRELATIONS}:
        residual_std, correlations = _patches(level, valid_tray, settings.patch)
        if residual_std.size == 0:
            raise ValueError(
                f"no complete {settings.patch} x {settings.patch} px tray patch in the image; "
                "lower grasp.depth_model.measure.patch or check the tray mask"
            )
        stats["patch_noise"] = float(np.median(residual_std))
        stats["pixel_noise"] = _pixel_noise(level, valid_tray)
        for lag in LAGS:
            values = correlations[lag]
            stats[f"autocorrelation_{lag}"] = float(values.mean()) if values.size else np.nan
    noise = stats["patch_noise"]
    grey = None if colour is None else cv2.cvtColor(colour, cv2.COLOR_BGR2GRAY).astype(float)
    depth_rises, colour_rises = [], []
    for pile, _ in piles if want & {"edge_rise_depth", "edge_rise_colour"} else []:
        for profile_depth, profile_grey in _profiles(level, grey, pile, height > 0, settings):
            rise = _rise(profile_depth, settings.min_step * noise)
            if rise is not None:
                depth_rises.append(rise)
            if profile_grey is not None:
                rise = _rise(profile_grey, settings.min_step_grey)
                if rise is not None:
                    colour_rises.append(rise)
    stats["edge_rise_depth"] = float(np.median(depth_rises)) if depth_rises else float("nan")
    stats["edge_rise_colour"] = float(np.median(colour_rises)) if colour_rises else float("nan")
    standouts: dict[bool, list[float]] = {True: [], False: []}
    spreads: list[float] = []
    peaks: list[float] = []
    for pile, isolated in piles:
        above = _above_ring(level, pile, valid_tray, settings.ring_px)
        if above.size:
            standouts[isolated].append(float(np.median(above)))
            if isolated:
                quartile_3, quartile_1, peak = np.percentile(above, [75, 25, 90])
                spreads.append(float(quartile_3 - quartile_1))
                peaks.append(float(peak))
    stats["standout_isolated"] = _median(standouts[True])
    stats["standout_isolated_spread"] = _median(spreads)
    stats["standout_isolated_peak"] = _median(peaks)
    stats["standout_pile"] = _median(standouts[False])
    masks = [pile for pile, _ in piles]
    on_piles = np.any(masks, axis=0) if masks else np.zeros_like(tray)
    stats["invalid_instrument"] = float(np.mean(height[on_piles] == 0)) if on_piles.any() else 0.0
    stats["invalid_tray"] = float(np.mean(height[tray] == 0)) if tray.any() else 0.0
    stats["invalid_edge_share"] = _edge_share(height, masks, settings.edge_px)
    return stats, residual_std


def _median(values: list[float]) -> float:
    return float(np.median(values)) if values else float("nan")


def _patches(level, valid, size) -> tuple[np.ndarray, dict[int, np.ndarray]]:
    # Non-overlapping size x size patches wholly on the tray: the plane residual's std; the
    # autocorrelation on 2 size patches (so that lag 4 has pairs enough).
    residual = _plane_residuals(level, valid, size)
    std = residual.reshape(len(residual), -1).std(axis=1)
    big = _plane_residuals(level, valid, 2 * size)
    variance = (big**2).mean(axis=(1, 2))
    keep = variance > 1e-12
    big, variance = big[keep], variance[keep]
    correlations = {}
    for lag in LAGS:
        across = (big[:, :, lag:] * big[:, :, :-lag]).mean(axis=(1, 2))
        down = (big[:, lag:, :] * big[:, :-lag, :]).mean(axis=(1, 2))
        values = (across + down) / 2 / variance
        correlations[lag] = values
    return std, correlations


def _plane_residuals(level: np.ndarray, valid: np.ndarray, size: int) -> np.ndarray:
    # The residuals (P, size, size) of a least-squares plane on every wholly valid block.
    rows, cols = level.shape[0] // size, level.shape[1] // size
    if rows == 0 or cols == 0:
        return np.zeros((0, size, size))

    def blocks(image):
        cut = image[: rows * size, : cols * size]
        return cut.reshape(rows, size, cols, size).swapaxes(1, 2).reshape(-1, size * size)

    whole = blocks(valid).all(axis=1)
    values = blocks(level)[whole]
    # On a whole block the centred row and column coordinates are orthogonal to each other
    # and to the constant, so the least-squares plane is three independent projections.
    r, c = np.indices((size, size))
    r = (r - r.mean()).ravel()
    c = (c - c.mean()).ravel()
    residual = values - values.mean(axis=1, keepdims=True)
    residual -= np.outer(values @ r / (r @ r), r) + np.outer(values @ c / (c @ c), c)
    return residual.reshape(-1, size, size)


def _pixel_noise(level: np.ndarray, valid: np.ndarray) -> float:
    second = []
    for axis in (0, 1):
        d = np.diff(level, n=2, axis=axis)
        ok = np.ones(d.shape, bool)
        for shift in range(3):
            ok &= np.take(valid, range(shift, shift + d.shape[axis]), axis=axis)
        second.append(d[ok])
    values = np.concatenate(second)
    if values.size == 0:
        return float("nan")
    # Not the MAD: on integer levels with sub-level noise the median absolute value is 0 or 1.
    return float(np.std(values) / np.sqrt(6.0))


def _profiles(level, grey, pile, readable, settings: Settings):
    # Profiles along the outward normal of the pile's outer contour, every edge_spacing_px
    # boundary points, from edge_profile_px inside to edge_profile_px outside.
    contours, _ = cv2.findContours(pile.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    reach = settings.edge_profile_px
    t = np.arange(-reach, reach + 1, dtype=float)
    h, w = level.shape
    for contour in contours:
        points = contour[:, 0, :].astype(float)
        if len(points) < 8:
            continue
        for k in range(0, len(points), settings.edge_spacing_px):
            tangent = points[(k + 3) % len(points)] - points[k - 3]
            norm = np.hypot(*tangent)
            if norm < 1e-6:
                continue
            normal = np.array([tangent[1], -tangent[0]]) / norm
            if pile[
                int(np.clip(round(points[k, 1] + 2 * normal[1]), 0, h - 1)),
                int(np.clip(round(points[k, 0] + 2 * normal[0]), 0, w - 1)),
            ]:
                normal = -normal  # point outwards
            xs = points[k, 0] + t * normal[0]
            ys = points[k, 1] + t * normal[1]
            if xs.min() < 0 or ys.min() < 0 or xs.max() > w - 1 or ys.max() > h - 1:
                continue
            map_x, map_y = xs.astype(np.float32)[None], ys.astype(np.float32)[None]
            ok = cv2.remap(readable.astype(np.float32), map_x, map_y, cv2.INTER_NEAREST)[0]
            if not ok.all():
                continue
            depth = cv2.remap(level.astype(np.float32), map_x, map_y, cv2.INTER_LINEAR)[0]
            colour = None
            if grey is not None:
                colour = cv2.remap(grey.astype(np.float32), map_x, map_y, cv2.INTER_LINEAR)[0]
            yield depth.astype(float), None if colour is None else colour.astype(float)


def _rise(profile: np.ndarray, min_step: float) -> float | None:
    # 10-90 % rise between the profile's two ends (means of their first/last 3 samples),
    # measured on its running extreme towards the far end (monotone), in samples (px).
    inside, outside = profile[:3].mean(), profile[-3:].mean()
    step = inside - outside
    if abs(step) < max(min_step, 1e-9):
        return None
    normalised = (profile - outside) / step  # 1 inside, 0 outside
    monotone = np.minimum.accumulate(normalised)
    below_90 = np.flatnonzero(monotone < 0.9)
    below_10 = np.flatnonzero(monotone < 0.1)
    if not below_90.size or not below_10.size:
        return None
    return float(_crossing(monotone, 0.1, below_10[0]) - _crossing(monotone, 0.9, below_90[0]))


def _crossing(values: np.ndarray, level: float, index: int) -> float:
    if index == 0:
        return 0.0
    a, b = values[index - 1], values[index]
    return index - 1 + (a - level) / max(a - b, 1e-9)


def _above_ring(level, pile, tray, ring_px) -> np.ndarray:
    # The readable pile pixels' heights above the plane through the tray ring around the pile.
    inner = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * ring_px[0] + 1,) * 2)
    outer = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * ring_px[1] + 1,) * 2)
    grown = pile.astype(np.uint8)
    ring = (cv2.dilate(grown, outer) > 0) & ~(cv2.dilate(grown, inner) > 0) & tray
    readable = pile & (level > 0)
    if ring.sum() < 3 or not readable.any():
        return np.zeros(0)
    rows, cols = np.nonzero(ring)
    design = np.column_stack([rows, cols, np.ones(len(rows))])
    plane, *_ = np.linalg.lstsq(design, level[ring], rcond=None)
    rows, cols = np.nonzero(readable)
    return level[readable] - np.column_stack([rows, cols, np.ones(len(rows))]) @ plane


def _edge_share(height, piles, edge_px) -> float:
    zeros = band = 0
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * edge_px + 1,) * 2)
    for pile in piles:
        core = cv2.erode(pile.astype(np.uint8), kernel) > 0
        edge = pile & ~core
        zeros += int(np.sum(pile & (height == 0)))
        band += int(np.sum(edge & (height == 0)))
    return float(band / zeros) if zeros else float("nan")


def jpeg_quality(path: str | Path) -> int:
    """The IJG quality (1-100) whose luminance table is nearest the file's first table.

    Raises
    ------
    ValueError
        Naming `path`, when it is no JPEG with a quantisation table.
    """
    try:
        with Image.open(path) as image:
            tables = getattr(image, "quantization", None)
    except OSError as error:
        raise ValueError(f"{path}: not a readable image ({error})") from None
    if not tables:
        raise ValueError(f"{path}: no JPEG quantisation table (not a JPEG file?)")
    # Pillow gives the tables in natural (row-major) order, as libjpeg's standard table is.
    table = np.asarray(tables[min(tables)], dtype=float)
    errors = [np.abs(_ijg_table(q) - table).sum() for q in range(1, 101)]
    return int(np.argmin(errors) + 1)


def _ijg_table(quality: int) -> np.ndarray:
    scale = 5000 / quality if quality < 50 else 200 - 2 * quality
    return np.clip((_IJG_LUMINANCE * scale + 50) // 100, 1, 255)

"""Foreground of a pad image from a Gaussian-mixture background model of the empty pad.

The paper records a frame of the empty pad, builds OpenCV's Gaussian-mixture background model
(Zivkovic and van der Heijden, its reference [29]) from it and subtracts it from the frame that
holds the instrument. The dataset has no empty-pad frame, so one is reconstructed from the
image itself (:mod:`rsn.recognition.pad_fit`): a smooth illumination field, the empty-pad frame
``I_{t-1}``, which the model learns as its single frame, with the robust spread of the pad's
pixels about the field as the initial variance (the pad's wrinkles and noise). The
reconstruction uses nothing but the image's own colours, so it never sees the image's size or
aspect ratio. On the robot the model would be built once per pad, from a real empty frame;
here it is built per image (``bench/bench_recognition.py`` times both).

Four methods (``recognition.background.method``):

``ring``
    The field fitted to a ring just inside the border
    (:func:`~rsn.recognition.pad_fit.empty_pad_frame`), on the image as it is. Needs the
    dataset's crop.
``robust``
    Padding-aware: the border rows and columns that carry no picture (a replicated line, a
    flat fill: :func:`~rsn.recognition.pad_fit.content_box`) are cut off first, as a camera's
    valid area would be; the picture passes a ``denoise_px`` median filter (sensor noise and
    JPEG blocks would otherwise inflate the variance until the low-contrast steel drowns; a
    median keeps the instrument's edges where a Gaussian would spread them into the pad); the
    field is fitted to the whole picture with the instrument excluded iteratively
    (:func:`~rsn.recognition.pad_fit.robust_pad_frame`).
``shading``
    ``robust``, unless its smooth field misses the pad's light (a median that keeps shadow
    edges, :func:`~rsn.recognition.pad_fit.pad_light`) by more than ``shading_tolerance``
    over more than ``shading_min_fraction`` of the picture
    (:func:`~rsn.recognition.pad_fit.unexplained`): a cast shadow. Then the picture is
    RELIT: divided by that light, times a fixed grey
    (:func:`~rsn.recognition.pad_fit.under_light`). A cast shadow, a gradient or a warmer lamp
    multiplies pad and steel alike, so the relit picture is the scene under uniform light;
    the model is that uniform pad (the frame is grey ``RELIT_LEVEL``), its variance the
    relit pad's robust spread. The instrument's reflectance ratio to the pad survives a
    shadow, its absolute contrast does not (the ``robust`` model's failure). A relit model
    relights every frame it is given by that frame's own light (on the robot the arm's
    shadow moves); the test is made once, when the model is fitted.
``chromatic``
    ``shading`` with shadow-invariant evidence, for the pictures ``shading`` relights (the
    others keep the ``robust`` model, their masks bit-equal to it). A cast shadow multiplies
    the three channels by one gain, so it keeps the pad's chromaticity; the steel, yellowish
    or grey on the bluish pad, departs from it
    (:func:`~rsn.recognition.pad_fit.chroma_distortion`, in robust standard deviations of
    the pad's own chromaticity, :func:`~rsn.recognition.pad_fit.chroma_reference`). It is
    used twice. (1) The light: pixels beyond ``chroma_exclude_sigmas`` are left out of the
    light's median, so the instrument's dark steel no longer tips the
    light of a window near a shadow edge (the relit steel came out pad-bright there, and the
    mask lost it). (2) The mask: a relit pixel is foreground only within ``chroma_near_px``
    of chromatic evidence (beyond ``chroma_near_sigmas``, opened by a 3 px square against
    the pad's speckle): a light edge the median rounds (a wide penumbra, a narrow band) or
    misplaces relights to a bright or dark strip of the pad's chromaticity, far from any
    steel, and drops out; the steel's own outline, sharper in brightness than in JPEG's
    half-resolution chromaticity, is kept from the relit picture. Relit steel stands out
    more than the same steel under the ``robust`` model (the relit pad is flatter, its
    spread smaller), so the relit variance is ``chroma_variance_scale`` times its spread:
    set so that a clean picture relit gives ``robust``'s mask (``conf/recognition``).
    Two more uses of the evidence fix the relit picture: steel pixels (beyond
    ``chroma_near_sigmas``) take the plain bilinear light, not the edge-aware choice by a
    pixel's own colour (right for the pad, but dark steel took the darker light and came out
    pad-bright, lost to the mask and dimmed in ``R``); and outside the mask the scene is
    clipped to the relit grey +- ``chroma_clip_sigmas`` of the model's spread, so a strip of
    pad that a misjudged light edge relit too bright or too dark does not enter ``R``'s
    gradients.
    Three rules keep the relit picture close to what a uniform lamp would have shown
    (measured without labels by ``bench/bench_lighting.py --fidelity``: the lit chain's mask
    and ROI-HOG against the clean image's). (a) The scene, the picture the instrument is cut
    from, is the picture AS IT IS divided by the light, never its denoised copy, which only
    the model sees: ``R``'s features are learnt on pictures as they are, and the median takes
    the steel's fine texture (a clean picture relit from its copy lies twice as far, in
    ROI-HOG, from its own). (b) The relit model's variance is the spread of the relit pad
    where the light is at least its median: relighting divides a shadow's noise by its light,
    and with the shadow's spread in it the model widens until low-contrast steel in the light
    drowns. (c) On an edge of the light (the shrunk light's 3x3 maximum and minimum differing
    by more than ``chroma_edge_tolerance`` of the maximum,
    :func:`~rsn.recognition.pad_fit.light_edges`), a relit pixel is foreground only on
    chromatic evidence itself, not merely near it: a shadow's border is where the light is
    least certain, and pad relit a little too bright or dark there passes within
    ``chroma_near_px`` of the steel. (a) and (b) hold for ``shading``'s relit pictures too.
    A picture the smooth field explains but whose field is steep (its darkest point below
    ``chroma_flat_ratio`` of its brightest: a strong gradient of the lamp, never a clean
    picture of the data set) is FLATTENED: divided by that field, times ``RELIT_LEVEL``,
    the model the grey pad with the robust variance in those units; the instrument is cut
    from the picture as it is, flattened, so the dark side's steel keeps its contrast.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import cv2
import numpy as np

from rsn.recognition.pad_fit import (
    RELIT_LEVEL,
    chroma_distortion,
    chroma_fit,
    content_box,
    empty_pad_frame,
    full_light,
    light_edges,
    pad_light,
    robust_pad_frame,
    shrink,
    under_light,
    unexplained,
)
from rsn.recognition.settings import BackgroundSettings

# OpenCV clamps the mixture's variances to this range (its defaults); the initial variance too.
_VAR_MIN, _VAR_MAX = 4.0, 75.0
# Median absolute deviation to standard deviation, for Gaussian noise.
_MAD_TO_SIGMA = 1.4826


@dataclass(frozen=True)
class ChromaEvidence:
    """The ``chromatic`` method's shadow-invariant evidence (module docstring).

    Attributes
    ----------
    centre, spread : (2,) float32
        The pad's chromaticity and its robust standard deviation
        (:func:`~rsn.recognition.pad_fit.chroma_reference`).
    exclude_sigmas : float
        Pixels farther than this are left out of the light's median.
    near_sigmas : float
        Pixels farther than this are chromatic evidence of the instrument.
    near_px : int
        A relit foreground pixel must lie this close (px) to chromatic evidence.
    clip_sigmas : float
        The scene's pad (outside the mask) is clipped to the relit grey +- this many of the
        model's standard deviations.
    edge_tolerance : float
        On an edge of the light (:func:`~rsn.recognition.pad_fit.light_edges` at this
        tolerance) only chromatic evidence itself is near it (:meth:`near`).
    """

    centre: np.ndarray
    spread: np.ndarray
    exclude_sigmas: float
    near_sigmas: float
    near_px: int
    clip_sigmas: float
    edge_tolerance: float

    def distortion(self, picture: np.ndarray) -> np.ndarray:
        """(h, w) float32 :func:`~rsn.recognition.pad_fit.chroma_distortion` of `picture`."""
        return chroma_distortion(picture, self.centre, self.spread)

    def near(self, distortion: np.ndarray, light: np.ndarray) -> np.ndarray:
        """(h, w) uint8: 255 within :attr:`near_px` of chromatic evidence, 0 elsewhere; on an
        edge of the shrunk `light` (:func:`~rsn.recognition.pad_fit.pad_light`), 255 on the
        evidence only.

        A shadow's border is where the light is least certain: a pixel of it relit a little
        too bright or too dark is pad of the pad's chromaticity, and within ``near_px`` of
        the steel it would pass; there the instrument must show its own colour.
        """
        evidence = (distortion > self.near_sigmas).astype(np.uint8)
        evidence = cv2.morphologyEx(evidence, cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
        side = 2 * self.near_px + 1
        grown = cv2.dilate(evidence, cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (side, side)))
        edges = light_edges(light, tolerance=self.edge_tolerance, size_hw=distortion.shape)
        return np.where(edges, evidence, grown) * np.uint8(255)

    def light(
        self,
        picture: np.ndarray,
        distortion: np.ndarray,
        *,
        window_px: int,
        scale: int,
        shrunk: np.ndarray | None = None,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The full-size light of `picture` (denoised) with the steel left out, and the
        mask's bound (:meth:`near`), from its :meth:`distortion`.

        `window_px`, `scale` and `shrunk` are :func:`~rsn.recognition.pad_fit.pad_light`'s.

        Returns
        -------
        light : (h, w, 3) uint8
            :func:`~rsn.recognition.pad_fit.full_light`, the steel taking the bilinear light.
        near : (h, w) uint8
        """
        small = pad_light(
            picture,
            window_px=window_px,
            scale=scale,
            exclude=distortion > self.exclude_sigmas,
            shrunk=shrunk,
        )
        steel = distortion > self.near_sigmas
        return full_light(picture, small, steel=steel), self.near(distortion, small)


@dataclass(frozen=True)
class PadModel:
    """The Gaussian-mixture background model of one empty pad.

    Attributes
    ----------
    frame : (h, w, 3) uint8
        The empty-pad frame ``I_{t-1}`` the model learnt (of the picture inside `box`).
    variance : float
        Its initial per-pixel variance (grey levels squared, clipped to OpenCV's range).
    subtractor : cv2.BackgroundSubtractorMOG2
        Trained on `frame` only; :func:`foreground_mask` applies it with ``learningRate=0``.
    box : (int, int, int, int)
        ``(top, bottom, left, right)``: the part of the camera's image that is picture.
    denoise_px : int
        Side of the median filter an image passes before it meets the model (0: none).
    shading : (int, int) or None
        ``(window_px, scale)`` of :func:`~rsn.recognition.pad_fit.pad_light`: an image is
        relit by its own light before it meets the model (``shading``, fitted on a shadowed
        picture); None: as it is.
    chroma : ChromaEvidence or None
        ``chromatic`` on a relit picture: the light and the mask use the chromaticity
        (module docstring); None otherwise.
    flat : (h, w, 3) uint8 or None
        ``chromatic`` on a steep smooth field: the field every image is divided by before it
        meets the model (module docstring); None otherwise.
    """

    frame: np.ndarray
    variance: float
    subtractor: cv2.BackgroundSubtractorMOG2
    box: tuple[int, int, int, int]
    denoise_px: int
    shading: tuple[int, int] | None = None
    chroma: ChromaEvidence | None = None
    flat: np.ndarray | None = None

    def picture(self, image: np.ndarray) -> np.ndarray:
        """The part of `image` inside :attr:`box`."""
        top, bottom, left, right = self.box
        return image[top:bottom, left:right]


def fit_pad(image: np.ndarray, settings: BackgroundSettings) -> PadModel:
    """The background model of the empty pad behind `image`.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image with an instrument (or the empty pad itself).
    settings : BackgroundSettings
        ``method`` ``ring``, ``robust``, ``shading`` or ``chromatic`` (module docstring).

    Returns
    -------
    PadModel

    Notes
    -----
    MOG2's shadow detection is off: it takes a pixel of the pad's chromaticity that is darker
    than the pad for shadow, and that is exactly what the instruments' grey steel parts look like
    (they would be cut out of the foreground). ``shading`` removes shadows before the model
    instead, by the picture's own light, never by a colour rule.
    """
    return _fitted(image, settings).model


def fit_pad_foreground(
    image: np.ndarray, settings: BackgroundSettings
) -> tuple[PadModel, np.ndarray]:
    """:func:`fit_pad` of `image`, then :func:`foreground_mask` of `image` under that model.

    The same model and mask as the two calls, with the picture median-filtered once, not twice
    (``robust``: a tenth of the chain's time on an image). `settings.smooth_px` is the mask's.
    """
    return fit_pad_scene(image, settings)[:2]


def fit_pad_scene(
    image: np.ndarray, settings: BackgroundSettings
) -> tuple[PadModel, np.ndarray, np.ndarray]:
    """:func:`fit_pad_foreground`, and the picture the instrument is cut from.

    Returns
    -------
    model : PadModel
    mask : (h, w) uint8
    scene : (h, w, 3) uint8
        The picture as it is (``ring``, ``robust``), or as it is relit or flattened by the
        light found on its denoised copy (``shading``, ``chromatic``): the instrument under
        uniform light, no shadow edge across its ROI (:func:`_scene`).
    """
    fitted = _fitted(image, settings)
    mask = _foreground(fitted.model, fitted.picture, settings.smooth_px, fitted.near)
    return fitted.model, mask, _scene(fitted.model, fitted.model.picture(image), fitted.light, mask)


class _Fit(NamedTuple):
    # The model; the picture it learnt from, as the model sees images (denoised, relit or
    # flattened); the ``chromatic`` mask's bound (ChromaEvidence.near; None: no bound); the
    # full-size light a relit picture was divided by (full_light; None: not relit).
    model: PadModel
    picture: np.ndarray
    near: np.ndarray | None
    light: np.ndarray | None


def _fitted(image: np.ndarray, settings: BackgroundSettings) -> _Fit:
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    shading, chroma, near, flat, light = None, None, None, None, None
    if settings.method == "ring":
        box, size = (0, image.shape[0], 0, image.shape[1]), 0
        picture = image
        frame, variance = empty_pad_frame(
            image, ring_px=settings.ring_px, inset_px=settings.inset_px
        )
    else:
        box, size = content_box(image), settings.denoise_px
        top, bottom, left, right = box
        picture = _denoised(image[top:bottom, left:right], size)
        frame, variance = robust_pad_frame(
            picture,
            step_px=settings.fit_step_px,
            outlier_sigmas=settings.outlier_sigmas,
            iterations=settings.iterations,
        )
        if settings.method in ("shading", "chromatic"):
            shrunk = shrink(picture, settings.shading_scale)
            small = pad_light(
                picture,
                window_px=settings.shading_window_px,
                scale=settings.shading_scale,
                shrunk=shrunk,
            )
            missed = unexplained(small, frame, tolerance=settings.shading_tolerance)
            # Relit only when the smooth field misses a shadow's worth of the pad: a picture
            # it explains keeps the robust model, and every uniform-light result with it.
            if missed > settings.shading_min_fraction:
                shading = (settings.shading_window_px, settings.shading_scale)
                scale = 1.0
                if settings.method == "chromatic":
                    centre, chroma_spread, distortion = chroma_fit(
                        picture, step_px=settings.fit_step_px
                    )
                    chroma = ChromaEvidence(
                        centre=centre,
                        spread=chroma_spread,
                        exclude_sigmas=settings.chroma_exclude_sigmas,
                        near_sigmas=settings.chroma_near_sigmas,
                        near_px=settings.chroma_near_px,
                        clip_sigmas=settings.chroma_clip_sigmas,
                        edge_tolerance=settings.chroma_edge_tolerance,
                    )
                    light, near = chroma.light(
                        picture,
                        distortion,
                        window_px=settings.shading_window_px,
                        scale=settings.shading_scale,
                        shrunk=shrunk,
                    )
                    scale = settings.chroma_variance_scale
                else:
                    light = full_light(picture, small)
                picture = under_light(picture, light)
                frame = np.full_like(picture, int(RELIT_LEVEL))
                variance = scale * _lit_pad_variance(picture, light, settings.fit_step_px)
            elif settings.method == "chromatic" and _darkest_to_brightest(frame) < (
                settings.chroma_flat_ratio
            ):
                flat = frame
                level = float(np.median(frame))
                picture = _flattened(picture, flat)
                frame = np.full_like(picture, int(RELIT_LEVEL))
                # The robust spread about the field, in the flattened picture's units.
                variance *= (RELIT_LEVEL / max(level, 1.0)) ** 2
    variance = float(np.clip(variance, _VAR_MIN, _VAR_MAX))
    subtractor = cv2.createBackgroundSubtractorMOG2(
        history=1, varThreshold=settings.var_threshold, detectShadows=False
    )
    # Learnt from one frame, every pixel's mixture holds a single Gaussian: one component gives
    # the same masks as OpenCV's five at half the cost per frame.
    subtractor.setNMixtures(1)
    subtractor.setVarInit(variance)
    subtractor.apply(frame, learningRate=1.0)
    model = PadModel(
        frame=frame,
        variance=variance,
        subtractor=subtractor,
        box=box,
        denoise_px=size,
        shading=shading,
        chroma=chroma,
        flat=flat,
    )
    return _Fit(model, picture, near, light)


def _lit_pad_variance(relit_picture: np.ndarray, light: np.ndarray, step_px: int) -> float:
    # The relit pad is grey RELIT_LEVEL by construction; its variance about it (robust: the
    # instrument is a minority), on the fit's grid where the light is at least its median.
    # Relighting divides the pad's noise by the light, so a shadowed pad's spread is inflated;
    # the brighter half is the pad under the lamp, as on a clean picture (where the two halves
    # barely differ): with all of it, a shadow's noise would widen the model until the steel
    # in the light drowns.
    # In integers (the channels' sum for their mean; absolute deviations from the integer
    # level): the medians are those of the floats, exactly.
    offset = step_px // 2
    grid = relit_picture[offset::step_px, offset::step_px].reshape(-1, 3)
    grey = light[offset::step_px, offset::step_px].reshape(-1, 3).sum(axis=1, dtype=np.uint16)
    lit = np.ascontiguousarray(grid[grey >= np.median(grey)])
    deviation = cv2.absdiff(lit, np.full_like(lit, int(RELIT_LEVEL)))
    spread = _MAD_TO_SIGMA * np.median(deviation, axis=0).astype(np.float32)
    return float(np.mean(spread**2))


def foreground_mask(model: PadModel, image: np.ndarray, *, smooth_px: int) -> np.ndarray:
    """Foreground of `image`'s picture (:meth:`PadModel.picture`) under the background `model`.

    Parameters
    ----------
    model : PadModel
        From :func:`fit_pad` (its frame size must be the picture's).
    image : (H, W, 3) uint8
        BGR pad image.
    smooth_px : int, keyword-only
        Side of the structuring element: a closing bridges the instrument's thin, shiny
        parts, then an opening removes speckle of the pad's texture.

    Returns
    -------
    (h, w) uint8
        255 on the foreground, 0 elsewhere, over the picture.
    """
    return foreground_scene(model, image, smooth_px=smooth_px)[0]


def foreground_scene(
    model: PadModel, image: np.ndarray, *, smooth_px: int
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`foreground_mask`, and the picture the instrument is cut from (as in
    :func:`fit_pad_scene`): ``(mask (h, w) uint8, scene (h, w, 3) uint8)``."""
    picture = model.picture(image)
    if picture.shape != model.frame.shape:
        raise ValueError(f"image {image.shape} does not fit the pad model {model.frame.shape}")
    denoised = _denoised(picture, model.denoise_px)
    if model.flat is not None:
        mask = _foreground(model, _flattened(denoised, model.flat), smooth_px)
        return mask, _scene(model, picture, None, mask)
    if model.shading is None:
        return _foreground(model, denoised, smooth_px), picture
    window_px, scale = model.shading
    near = None
    if model.chroma is None:
        light = full_light(denoised, pad_light(denoised, window_px=window_px, scale=scale))
    else:
        distortion = model.chroma.distortion(denoised)
        light, near = model.chroma.light(denoised, distortion, window_px=window_px, scale=scale)
    mask = _foreground(model, under_light(denoised, light), smooth_px, near)
    return mask, _scene(model, picture, light, mask)


def _scene(
    model: PadModel, picture: np.ndarray, light: np.ndarray | None, mask: np.ndarray
) -> np.ndarray:
    # The picture the instrument is cut from: as it is, relit by (divided by) the light or
    # flattened by the field found on its denoised copy, never that copy itself. R's features
    # are learnt from pictures as they are, and the median filter takes the steel's fine
    # texture (its HOG moves a clean picture, relit, twice as far from the picture's own:
    # ``bench/bench_lighting.py --fidelity``).
    if model.flat is not None:
        return _flattened(picture, model.flat)
    if light is None:
        return picture
    scene = under_light(picture, light)
    return scene if model.chroma is None else _clip_pad(model, scene, mask)


def _clip_pad(model: PadModel, scene: np.ndarray, mask: np.ndarray) -> np.ndarray:
    # ``chromatic``'s scene: outside the mask, the relit picture clipped to the relit pad's
    # grey +- clip_sigmas of the model's spread (the pad's wrinkles kept, a mis-relit strip
    # along a shadow edge flattened); the instrument as relit.
    half = model.chroma.clip_sigmas * float(np.sqrt(model.variance))
    low, high = int(np.floor(RELIT_LEVEL - half)), int(np.ceil(RELIT_LEVEL + half))
    out = np.clip(scene, max(low, 0), min(high, 255)).astype(np.uint8)
    cv2.copyTo(scene, mask, out)
    return out


def _foreground(
    model: PadModel, denoised: np.ndarray, smooth_px: int, near: np.ndarray | None = None
) -> np.ndarray:
    mask = model.subtractor.apply(denoised, learningRate=0.0)
    if near is not None:
        # ``chromatic``: relit brightness counts only near chromatic evidence.
        mask = cv2.bitwise_and(mask, near)
    if smooth_px > 1:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (smooth_px, smooth_px))
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    return mask


def _darkest_to_brightest(frame: np.ndarray) -> float:
    # The smooth field's darkest grey over its brightest (1: flat), on every 4th pixel of each
    # row and column and the last ones (a quadratic field varies little between them).
    rows = np.r_[0 : frame.shape[0] : 4, frame.shape[0] - 1]
    columns = np.r_[0 : frame.shape[1] : 4, frame.shape[1] - 1]
    grey = frame[np.ix_(rows, columns)].astype(np.float32).mean(axis=2)
    return float(grey.min() / max(float(grey.max()), 1.0))


def _flattened(picture: np.ndarray, field: np.ndarray) -> np.ndarray:
    # The picture under the field's light made uniform: divided by it, times RELIT_LEVEL.
    return cv2.divide(picture, np.maximum(field, 1), scale=RELIT_LEVEL)


def _denoised(image: np.ndarray, size: int) -> np.ndarray:
    return cv2.medianBlur(image, size) if size > 1 else image

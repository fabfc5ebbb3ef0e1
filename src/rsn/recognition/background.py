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

Two methods (``recognition.background.method``):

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
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from rsn.recognition.pad_fit import content_box, empty_pad_frame, robust_pad_frame
from rsn.recognition.settings import BackgroundSettings

# OpenCV clamps the mixture's variances to this range (its defaults); the initial variance too.
_VAR_MIN, _VAR_MAX = 4.0, 75.0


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
    """

    frame: np.ndarray
    variance: float
    subtractor: cv2.BackgroundSubtractorMOG2
    box: tuple[int, int, int, int]
    denoise_px: int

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
        ``method`` ``ring`` or ``robust`` (module docstring).

    Returns
    -------
    PadModel

    Notes
    -----
    MOG2's shadow detection is off: it takes a pixel of the pad's chromaticity that is darker
    than the pad for shadow, and that is exactly what the instruments' grey steel parts look like
    (they would be cut out of the foreground); the pad's own shadows are faint.
    """
    return _fitted(image, settings)[0]


def fit_pad_foreground(
    image: np.ndarray, settings: BackgroundSettings
) -> tuple[PadModel, np.ndarray]:
    """:func:`fit_pad` of `image`, then :func:`foreground_mask` of `image` under that model.

    The same model and mask as the two calls, with the picture median-filtered once, not twice
    (``robust``: a tenth of the chain's time on an image). `settings.smooth_px` is the mask's.
    """
    model, picture = _fitted(image, settings)
    return model, _foreground(model, picture, settings.smooth_px)


def _fitted(image: np.ndarray, settings: BackgroundSettings) -> tuple[PadModel, np.ndarray]:
    # The model and the picture it learnt from, as the model sees images (denoised).
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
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
        frame=frame, variance=variance, subtractor=subtractor, box=box, denoise_px=size
    )
    return model, picture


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
    picture = model.picture(image)
    if picture.shape != model.frame.shape:
        raise ValueError(f"image {image.shape} does not fit the pad model {model.frame.shape}")
    return _foreground(model, _denoised(picture, model.denoise_px), smooth_px)


def _foreground(model: PadModel, denoised: np.ndarray, smooth_px: int) -> np.ndarray:
    mask = model.subtractor.apply(denoised, learningRate=0.0)
    if smooth_px > 1:
        kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (smooth_px, smooth_px))
        mask = cv2.morphologyEx(mask, cv2.MORPH_CLOSE, kernel)
        mask = cv2.morphologyEx(mask, cv2.MORPH_OPEN, kernel)
    return mask


def _denoised(image: np.ndarray, size: int) -> np.ndarray:
    return cv2.medianBlur(image, size) if size > 1 else image

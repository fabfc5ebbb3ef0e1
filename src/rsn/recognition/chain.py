"""The recognition chain, written once: pad model -> foreground -> ``R`` -> features.

:func:`locate` runs the paper's Figure 10 on one image (the foreground mask ``M`` under the
background model of the empty pad, the contour, the upright, handle-down ``R``) and returns every
intermediate a figure or a bench needs as a :class:`Finding`; :func:`describe` adds the three
features. An image without foreground gets ``roi = None`` and NaN ROI features (no exception),
so one bad image never stops a run; the evaluation counts such an image as misclassified.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

import numpy as np

from rsn.recognition.background import PadModel, fit_pad_scene, foreground_scene
from rsn.recognition.features import centre_canvas, efd_descriptor, hog_descriptor, to_gray
from rsn.recognition.roi import NoForegroundError, Roi, extract_roi
from rsn.recognition.settings import ChainSettings, FeatureSettings

FEATURES = ("hog", "efd", "roi_hog")


@dataclass(frozen=True)
class Finding:
    """What :func:`locate` found in one pad image.

    Attributes
    ----------
    frame : (h, w, 3) uint8
        The empty-pad frame the background model learnt.
    mask : (h, w) uint8
        The foreground mask ``M`` (255 = foreground).
    roi : Roi or None
        The instrument (``R`` is grey: the features see grey), None when nothing was found;
        its contour is in the picture's coordinates. Cut from the picture as it is, or
        relit (the ``shading`` background: no shadow edge across ``R``).
    box : (int, int, int, int)
        ``(top, bottom, left, right)``: the picture in the image (all of it unless padded).
    """

    frame: np.ndarray
    mask: np.ndarray
    roi: Roi | None
    box: tuple[int, int, int, int]


@dataclass(frozen=True)
class Description:
    """:func:`describe`'s result, small enough to keep for every image of a store.

    Attributes
    ----------
    roi : Roi or None
        The instrument (None when the image has no foreground).
    features : dict of str to (D,) float64
        ``hog``, ``efd`` and ``roi_hog`` (the ROI features NaN-filled when `roi` is None).
    """

    roi: Roi | None
    features: dict[str, np.ndarray]


def locate(image: np.ndarray, model: PadModel | None, settings: ChainSettings) -> Finding:
    """Foreground and ``R`` of one pad image under the background `model`.

    Parameters
    ----------
    image : (H, W, 3) uint8
        BGR pad image with an instrument.
    model : PadModel or None
        The empty pad's background model (on the robot, fitted once from an empty frame);
        None fits it from `image` itself (the dataset has no empty frame).
    settings : ChainSettings

    Returns
    -------
    Finding
    """
    if model is None:
        model, mask, scene = fit_pad_scene(image, settings.background)
    else:
        mask, scene = foreground_scene(model, image, smooth_px=settings.background.smooth_px)
    try:
        roi = extract_roi(to_gray(scene), mask, **settings.roi.options())
    except NoForegroundError:
        roi = None
    return Finding(frame=model.frame, mask=mask, roi=roi, box=model.box)


def whole_image_hog(image: np.ndarray, settings: FeatureSettings) -> np.ndarray:
    """The paper's HOG of the whole image, on the centre canvas."""
    canvas = centre_canvas(to_gray(image), canvas_hw=settings.canvas_hw)
    return hog_descriptor(canvas, **settings.hog.options())


def roi_features(
    roi_image: np.ndarray,
    contour: np.ndarray,
    settings: FeatureSettings,
    *,
    names: Collection[str] = ("efd", "roi_hog"),
) -> dict[str, np.ndarray]:
    """EFD of the upright `contour` ``(N, 2)`` and ROI-HOG of `roi_image` (``R``, uint8), or
    just those of them in `names`."""
    features = {}
    if "efd" in names:
        features["efd"] = efd_descriptor(contour, order=settings.efd_order)
    if "roi_hog" in names:
        features["roi_hog"] = hog_descriptor(to_gray(roi_image), **settings.roi_hog.options())
    return features


def describe(
    image: np.ndarray,
    settings: ChainSettings,
    *,
    model: PadModel | None = None,
    features: Collection[str] = FEATURES,
) -> Description:
    """:func:`locate` then the features of one BGR ``(H, W, 3)`` uint8 image.

    `features` names those computed; the others are NaN, so a caller that needs one saves the
    others' cost (the whole-image HOG, the EFD).
    """
    unknown = set(features) - set(FEATURES)
    if unknown:
        raise ValueError(f"unknown features {sorted(unknown)}; known: {', '.join(FEATURES)}")
    sizes = settings.features.sizes()
    values = {name: np.full(sizes[name], np.nan) for name in FEATURES}
    if "hog" in features:
        values["hog"] = whole_image_hog(image, settings.features)
    finding = locate(image, model, settings)
    if finding.roi is not None:
        values.update(
            roi_features(
                finding.roi.image, finding.roi.upright_contour, settings.features, names=features
            )
        )
    return Description(finding.roi, values)

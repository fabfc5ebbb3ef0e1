"""One pad image in, everything recognition needs out: foreground, ``R``, contour, features.

:func:`describe` runs the paper's chain on one image (background model of the empty pad →
foreground mask → contour → ``R``) and computes the three features; :func:`describe_store`
does it for every image of a recognition store, in parallel. An image without foreground gets
``found = False`` and NaN features (no exception), so one bad image never stops a run; the
evaluation counts such an image as misclassified.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import cv2
import numpy as np
from joblib import Parallel, delayed

from rsn.imagestore import ImageStore
from rsn.recognition.background import fit_background, foreground_mask
from rsn.recognition.features import center_canvas, efd_descriptor, hog_descriptor, to_gray
from rsn.recognition.roi import NoForegroundError, Roi, extract_roi

FEATURES = ("hog", "efd", "roi_hog")


@dataclass(frozen=True)
class Description:
    """What :func:`describe` found in one image.

    Attributes
    ----------
    roi : Roi or None
        The instrument (None when the image has no foreground).
    features : dict of str to (D,) float64
        ``hog``, ``efd`` and ``roi_hog`` (NaN-filled when `roi` is None, except ``hog``).
    """

    roi: Roi | None
    features: dict[str, np.ndarray]


def find_instrument(image: np.ndarray, params: Mapping[str, Any]) -> Roi:
    """Foreground and ``R`` of one BGR ``(H, W, 3)`` uint8 pad image (:class:`NoForegroundError`).

    `params` is ``cfg.recognition`` (its ``background`` and ``roi`` sections).
    """
    background, roi = params["background"], params["roi"]
    model = fit_background(
        image,
        ring_px=background["ring_px"],
        inset_px=background["inset_px"],
        var_threshold=background["var_threshold"],
    )
    mask = foreground_mask(model, image, smooth_px=background["smooth_px"])
    return extract_roi(
        to_gray(image),
        mask,
        min_area_px=roi["min_area_px"],
        blob_fraction=roi["blob_fraction"],
        group_px=roi["group_px"],
        edge_band_px=roi["edge_band_px"],
        margin_px=roi["margin_px"],
    )


def whole_image_hog(image: np.ndarray, params: Mapping[str, Any]) -> np.ndarray:
    """The paper's HOG of the whole image (``params`` = ``cfg.recognition``)."""
    hog = params["hog"]
    canvas = center_canvas(to_gray(image), canvas_hw=hog["canvas_hw"])
    return hog_descriptor(canvas, **_hog_options(hog))


def roi_features(
    roi_image: np.ndarray, contour: np.ndarray, params: Mapping[str, Any]
) -> dict[str, np.ndarray]:
    """EFD of the upright `contour` ``(N, 2)`` and HOG of ``R`` = `roi_image` (uint8).

    `params` is ``cfg.recognition``.
    """
    return {
        "efd": efd_descriptor(contour, order=params["efd"]["order"]),
        "roi_hog": hog_descriptor(to_gray(roi_image), **_hog_options(params["roi_hog"])),
    }


def feature_sizes(params: Mapping[str, Any]) -> dict[str, int]:
    """Length of each feature vector under `params` (``cfg.recognition``)."""
    sizes = {"efd": 4 * params["efd"]["order"]}
    for name in ("hog", "roi_hog"):
        width, height = params[name]["size_wh"]
        cell, block = params[name]["cell_px"], params[name]["block_cells"]
        blocks = (width // cell - block + 1) * (height // cell - block + 1)
        sizes[name] = blocks * block * block * params[name]["bins"]
    return sizes


def describe(image: np.ndarray, params: Mapping[str, Any]) -> Description:
    """Run the whole chain on one BGR ``(H, W, 3)`` uint8 image (`params`: ``cfg.recognition``)."""
    features = {"hog": whole_image_hog(image, params)}
    try:
        roi = find_instrument(image, params)
    except NoForegroundError:
        sizes = feature_sizes(params)
        features.update({name: np.full(sizes[name], np.nan) for name in ("efd", "roi_hog")})
        return Description(None, features)
    return Description(roi, {**features, **roi_features(roi.image, roi.upright_contour, params)})


def describe_store(
    store_path: str | Path, params: Mapping[str, Any], *, n_jobs: int, chunk: int = 64
) -> list[Description]:
    """:func:`describe` every image of the recognition store at `store_path`, in order."""
    total = len(ImageStore(store_path))
    starts = range(0, total, chunk)
    parts = Parallel(n_jobs=n_jobs)(
        delayed(_describe_range)(str(store_path), dict(params), start, min(start + chunk, total))
        for start in starts
    )
    return [description for part in parts for description in part]


def _describe_range(store_path: str, params: Mapping[str, Any], start: int, stop: int):
    # Parallelism is across images; OpenCV's own threads would only contend for the cores.
    cv2.setNumThreads(1)
    store = ImageStore(store_path)
    return [describe(np.asarray(store.get(i, "image")), params) for i in range(start, stop)]


def _hog_options(section: Mapping[str, Any]) -> dict[str, Any]:
    return {
        "size_wh": tuple(section["size_wh"]),
        "cell_px": section["cell_px"],
        "block_cells": section["block_cells"],
        "bins": section["bins"],
    }


def stack_features(descriptions: Sequence[Description]) -> dict[str, np.ndarray]:
    """``{feature: (N, D) float64}`` from `descriptions` (rows NaN where nothing was found)."""
    return {name: np.stack([d.features[name] for d in descriptions]) for name in FEATURES}


def whole_image_hogs(
    store_path: str | Path,
    rows: Sequence[int],
    params: Mapping[str, Any],
    *,
    n_jobs: int,
    chunk: int = 128,
) -> np.ndarray:
    """``(len(rows), D)`` float64: :func:`whole_image_hog` of the store's images `rows`."""
    rows = list(rows)
    parts = Parallel(n_jobs=n_jobs)(
        delayed(_hogs)(str(store_path), dict(params), rows[start : start + chunk])
        for start in range(0, len(rows), chunk)
    )
    return np.concatenate(parts)


def _hogs(store_path: str, params: Mapping[str, Any], rows: Sequence[int]) -> np.ndarray:
    store = ImageStore(store_path)
    return np.stack([whole_image_hog(np.asarray(store.get(i, "image")), params) for i in rows])

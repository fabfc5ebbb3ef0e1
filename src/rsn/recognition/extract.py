"""The chain of :mod:`rsn.recognition.chain` over a whole recognition store, in parallel.

Workers get the store's path and read their own images (nothing large crosses the process
boundary); OpenCV's own threads are off in them, since the parallelism is across images.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from pathlib import Path

import cv2
import numpy as np
from joblib import Parallel, delayed
from tqdm import tqdm

from rsn.imagestore import ImageStore
from rsn.recognition.chain import FEATURES, Description, describe, whole_image_hog
from rsn.recognition.settings import ChainSettings, FeatureSettings


def describe_store(
    store_path: str | Path,
    settings: ChainSettings,
    *,
    jobs: int,
    rows: Sequence[int] | None = None,
    transform: Callable[[np.ndarray, int], np.ndarray] | None = None,
    features: Collection[str] = FEATURES,
    chunk: int = 64,
    label: str = "describe",
) -> list[Description]:
    """:func:`~rsn.recognition.chain.describe` the images `rows` (all if None) of a store.

    Parameters
    ----------
    store_path : path-like
        A recognition image store (column ``image``).
    settings : ChainSettings
    jobs : int, keyword-only
        Worker processes.
    rows : sequence of int, optional, keyword-only
    transform : callable, optional, keyword-only
        ``transform(image, row) -> image`` applied before the chain (a perturbation); it must
        be picklable and deterministic given the row.
    features : collection of str, keyword-only
        The features computed, the others NaN (see :func:`~rsn.recognition.chain.describe`).
    chunk : int, keyword-only
        Most images per task (fewer when that leaves a worker fewer than two tasks).
    label : str, keyword-only
        The progress bar's label.
    """
    rows = list(range(len(ImageStore(store_path)))) if rows is None else [int(r) for r in rows]
    # At least two chunks per worker: 180 rows in chunks of 64 left one of two workers idle for
    # the last chunk (a third of the wall time); each row's description is the same either way.
    chunk = max(1, min(chunk, -(-len(rows) // (2 * max(jobs, 1)))))
    parts = Parallel(n_jobs=jobs, return_as="generator")(
        delayed(_describe_rows)(
            str(store_path), settings, rows[start : start + chunk], transform, features
        )
        for start in range(0, len(rows), chunk)
    )
    total = (len(rows) + chunk - 1) // chunk
    return [d for part in tqdm(parts, total=total, desc=label, leave=False) for d in part]


def _describe_rows(
    store_path: str,
    settings: ChainSettings,
    rows: Sequence[int],
    transform: Callable[[np.ndarray, int], np.ndarray] | None,
    features: Collection[str],
) -> list[Description]:
    cv2.setNumThreads(1)
    store = ImageStore(store_path)
    out = []
    for row in rows:
        image = np.ascontiguousarray(store.get(row, "image"))
        if transform is not None:
            image = transform(image, row)
        out.append(describe(image, settings, features=features))
    return out


def stack_features(descriptions: Sequence[Description]) -> dict[str, np.ndarray]:
    """``{feature: (N, D) float64}`` from `descriptions` (rows NaN where nothing was found)."""
    return {name: np.stack([d.features[name] for d in descriptions]) for name in FEATURES}


def whole_image_hogs(
    store_path: str | Path,
    rows: Sequence[int],
    settings: FeatureSettings,
    *,
    jobs: int,
    chunk: int = 128,
) -> np.ndarray:
    """``(len(rows), D)`` float64: the whole-image HOG of the store's images `rows`."""
    rows = list(rows)
    parts = Parallel(n_jobs=jobs)(
        delayed(_hogs)(str(store_path), settings, rows[start : start + chunk])
        for start in range(0, len(rows), chunk)
    )
    return np.concatenate(parts)


def _hogs(store_path: str, settings: FeatureSettings, rows: Sequence[int]) -> np.ndarray:
    cv2.setNumThreads(1)
    store = ImageStore(store_path)
    return np.stack([whole_image_hog(np.asarray(store.get(i, "image")), settings) for i in rows])

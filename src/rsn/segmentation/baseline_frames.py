"""The baselines on their frames: pixel counts of every candidate at every operating point.

A baseline method has candidates (grabCut: its iteration count; the snake: a kind of snake with
its parameters) and, per candidate, the same number of operating points (its swept parameter),
which trace its PR curve. The candidate is chosen per outer fold on that fold's training frames
(:mod:`rsn.segmentation.baseline_selection`); this module segments every frame with every
candidate at every point, in as few runs as each method allows ("units": one grabCut run per
marker radius gives every iteration count; one level-set run gives every checkpoint).

Baselines learn nothing, so a frame's result is the same in every fold and split: each unit's
counts (true/false positives, false negatives inside the evaluation region) are cached per frame
under a key of the frame's pixels and the unit's parameters (:func:`unit_key`), so a changed
candidate or radius recomputes only its own units. The frames drawn as examples also keep their
masks.
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from pathlib import Path

import cv2
import numpy as np
import pandas as pd
from joblib import Parallel, delayed
from tqdm import tqdm

from rsn.imagestore import ImageStore
from rsn.io import atomic_path
from rsn.seeding import int_seed
from rsn.segmentation.baselines import (
    chan_vese_masks,
    geodesic_masks,
    grabcut_masks,
    parametric_masks,
    pile_seeds,
)
from rsn.segmentation.frames import Frame, load_frame
from rsn.segmentation.mayo import mayo_mask

METHODS = ("grabcut", "snake")
SNAKE_KINDS = ("geodesic", "chan_vese", "parametric")
SWEEPS = {"geodesic": "checkpoints", "chan_vese": "checkpoints", "parametric": "radii"}
COLUMNS = ["sample", "candidate", "point", "param", "tp", "fp", "fn", "pixels"]


def method_units(method: str, options: dict) -> list[dict]:
    """The runs that give every candidate's every operating point of `method`.

    Parameters
    ----------
    method : str
        ``"grabcut"`` or ``"snake"``.
    options : dict
        The method's config section (``segmentation.baselines.<method>``).

    Returns
    -------
    list of dict
        Each: ``kind`` (the mask function), ``params`` (its keyword options), ``scale`` (the
        method's working resolution) and ``points``: ``(candidate, point index, swept value)`` of
        each mask the run returns, in order.
    """
    scale = float(options["scale"])
    if method == "grabcut":
        iterations = [int(n) for n in options["iterations"]]
        return [
            {
                "kind": "grabcut",
                "params": {"radius": float(radius), "iterations": iterations},
                "scale": scale,
                "points": [(f"iterations_{n}", j, float(radius)) for n in iterations],
            }
            for j, radius in enumerate(options["seed_radii"])
        ]
    if method != "snake":
        raise ValueError(f"unknown baseline {method!r}; use one of {METHODS}")
    units = []
    for name, candidate in options["candidates"].items():
        if candidate.get("kind") not in SWEEPS:
            raise ValueError(
                f"segmentation.baselines.snake.candidates.{name}.kind={candidate.get('kind')!r}: "
                f"use one of {SNAKE_KINDS}"
            )
        params = {key: value for key, value in candidate.items() if key != "kind"}
        sweep = params[SWEEPS[candidate["kind"]]]
        units.append(
            {
                "kind": candidate["kind"],
                "params": params,
                "scale": scale,
                "points": [(name, j, float(value)) for j, value in enumerate(sweep)],
            }
        )
    lengths = {unit["points"][0][0]: len(unit["points"]) for unit in units}
    if len(set(lengths.values())) != 1:
        raise ValueError(
            "segmentation.baselines.snake.candidates: every candidate needs the same number of "
            f"operating points (its PR curve is pooled over folds by point), got {lengths}"
        )
    return units


def unit_key(frame: Frame, unit: dict, mayo_settings: dict, seed: int) -> str:
    """Cache key of one unit on one frame: sha256 of the frame's pixels and every option."""
    digest = hashlib.sha256()
    for array in (frame.color, frame.depth, frame.label, frame.pile, frame.mayo, frame.valid):
        digest.update(np.ascontiguousarray(array).data)
    text = json.dumps(
        {
            "kind": unit["kind"],
            "params": unit["params"],
            "scale": unit["scale"],
            "mayo": mayo_settings,
            "seed": seed,
        },
        sort_keys=True,
    )
    digest.update(text.encode())
    return digest.hexdigest()


def baseline_frame_counts(
    store: ImageStore,
    samples: np.ndarray,
    method: str,
    settings: dict,
    *,
    seed: int,
    examples: set[int],
    cache: Path,
    jobs: int,
) -> tuple[pd.DataFrame, dict[int, np.ndarray]]:
    """Counts of every candidate and point of `method` on each of `samples`.

    Parameters
    ----------
    store : ImageStore
        The segmentation set.
    samples : (n,) int
        The frames.
    method : str
        ``"grabcut"`` or ``"snake"``.
    settings : dict
        The ``segmentation`` config section (``mayo``, ``baselines``).
    seed : int, keyword-only
        Root seed (grabCut's k-means initialisation: ``int_seed(seed, "grabcut", sample)``).
    examples : set of int, keyword-only
        Frames whose masks are kept.
    cache : Path, keyword-only
        Folder of the per-frame cache (created if missing).
    jobs : int, keyword-only
        Worker processes.

    Returns
    -------
    counts : pandas.DataFrame
        Columns :data:`COLUMNS`, one row per frame, candidate and point.
    masks : dict of int to (m, H, W) bool
        Per example frame, its masks in the order of the rows of that frame.
    """
    units = method_units(method, settings["baselines"][method])
    work = Parallel(n_jobs=jobs, return_as="generator")(
        delayed(_frame)(
            str(store.path), int(sample), units, settings["mayo"], seed, sample in examples, cache
        )
        for sample in samples
    )
    rows, masks = [], {}
    for sample, (frame_rows, frame_masks) in zip(
        samples, tqdm(work, desc=method, total=len(samples)), strict=True
    ):
        rows.extend(frame_rows)
        if frame_masks is not None:
            masks[int(sample)] = frame_masks
    return pd.DataFrame(rows, columns=COLUMNS), masks


_LEVEL_SETS: dict[str, Callable[..., list[np.ndarray]]] = {
    "geodesic": geodesic_masks,
    "chan_vese": chan_vese_masks,
}


# Options in full-resolution pixels, scaled with the working resolution.
_LENGTHS = {"radius", "seed_radius"}
_LENGTH_LISTS = {"radii"}


def _masks(frame: Frame, mayo: np.ndarray, unit: dict, seed: int) -> list[np.ndarray]:
    outputs = len(unit["points"])
    if not (frame.pile > 0).any():
        return [np.zeros(mayo.shape, bool)] * outputs
    scale = unit["scale"]
    params = {
        key: value * scale
        if key in _LENGTHS
        else [v * scale for v in value]
        if key in _LENGTH_LISTS
        else value
        for key, value in unit["params"].items()
    }
    color = _resized(frame.color, scale, cv2.INTER_AREA)
    small_mayo = _resized(mayo, scale, cv2.INTER_NEAREST)
    if unit["kind"] == "parametric":
        centroids = np.array(
            [np.argwhere(frame.pile == p).mean(0) for p in np.unique(frame.pile[frame.pile > 0])]
        )
        masks = parametric_masks(color, centroids * scale, small_mayo, **params)
    else:
        seeds = np.floor(pile_seeds(frame.pile) * scale).astype(np.int64)
        if unit["kind"] == "grabcut":
            masks = grabcut_masks(color, seeds, small_mayo, **params, seed=seed)
        elif unit["kind"] in _LEVEL_SETS:
            masks = _LEVEL_SETS[unit["kind"]](color, seeds, small_mayo, **params)
        else:
            raise ValueError(f"unknown snake kind {unit['kind']!r}; use one of {SNAKE_KINDS}")
    if scale == 1.0:
        return masks
    height, width = mayo.shape
    return [
        (cv2.resize(m.astype(np.uint8), (width, height), interpolation=cv2.INTER_NEAREST) > 0)
        & (mayo > 0)
        for m in masks
    ]


def _resized(image: np.ndarray, scale: float, interpolation: int) -> np.ndarray:
    if scale == 1.0:
        return image
    return cv2.resize(image, None, fx=scale, fy=scale, interpolation=interpolation)


def _frame(
    store_path: str,
    sample: int,
    units: list[dict],
    mayo_settings: dict,
    seed: int,
    keep: bool,
    cache: Path,
) -> tuple[list[dict], np.ndarray | None]:
    # One OpenCV thread: the workers already fill the cores (`jobs`), and grabCut's k-means
    # gives the same clusters on any number of threads.
    cv2.setNumThreads(1)
    frame = load_frame(ImageStore(store_path), sample)
    mayo = None
    region, truth = frame.region, frame.truth
    rows, kept = [], []
    for unit in units:
        unit_seed = int_seed(seed, "grabcut", sample) if unit["kind"] == "grabcut" else 0
        path = cache / f"{unit_key(frame, unit, mayo_settings, unit_seed)}.npz"
        stored = _read_cache(path, keep)
        if stored is None:
            if mayo is None:
                mayo = mayo_mask(frame.depth, **mayo_settings)
            masks = _masks(frame, mayo, unit, unit_seed)
            stored = {
                "tp": np.array([(m & truth & region).sum() for m in masks], np.int64),
                "fp": np.array([(m & ~truth & region).sum() for m in masks], np.int64),
                "fn": np.array([(~m & truth & region).sum() for m in masks], np.int64),
            }
            if keep:
                stored["masks"] = np.packbits(np.stack(masks), axis=-1)
            with atomic_path(path) as tmp, open(tmp, "wb") as handle:
                np.savez_compressed(handle, **stored)
        for (candidate, point, value), tp, fp, fn in zip(
            unit["points"], stored["tp"], stored["fp"], stored["fn"], strict=True
        ):
            rows.append(
                {
                    "sample": sample,
                    "candidate": candidate,
                    "point": point,
                    "param": value,
                    "tp": int(tp),
                    "fp": int(fp),
                    "fn": int(fn),
                    "pixels": int(region.sum()),
                }
            )
        if keep:
            kept.append(np.unpackbits(stored["masks"], axis=-1, count=truth.shape[1]) > 0)
    return rows, (np.concatenate(kept) if keep else None)


def _read_cache(path: Path, keep: bool) -> dict | None:
    if not path.is_file():
        return None
    with np.load(path) as data:
        if keep and "masks" not in data.files:
            return None
        return {key: data[key] for key in data.files}

"""The cold-run speed-ups of the baselines and recognition stages, each against its old path.

Each row times the old and the new path of one piece of work in the same run, in CPU seconds
of this process on one core (OpenCV and BLAS pinned to one thread), so a busy machine changes
the absolute times but hardly the ratio, and checks that both give the same result:

* SVM fits (``recognize_evaluate``'s folds, also ``recognize_search`` and
  ``recognize_robustness``): one-vs-rest ``SVC(kernel=...)`` (the old path) against
  :class:`~rsn.recognition.classifiers.KernelOvrSVM` (one kernel matrix shared by the machines),
  both behind the standardisation, fitted on grouped fold 0's training rows of each cached
  feature and predicting its test rows: same predictions?
* snake level sets (``segment_snake``): skimage's morphological geodesic active contour and
  Chan-Vese against :mod:`rsn.segmentation.morphological_snakes`, with the configured candidates
  on FRAMES compared frames at the snake's scale: the same level set at every iteration? The
  third candidate, the parametric snake (unchanged), is timed on the same frames for the
  stage's share.
* image store lookups (every stage that reads an image store; ``recognize_robustness`` reads
  15,000 images): a sample's shape from ``index.loc`` (the old path) against the store's NumPy
  table, for every field of STORE_READS samples of the segmentation set: the same arrays?
* chunks of the robustness chain (``recognize_robustness``): one perturbation cell (its 180
  images) through :func:`~rsn.recognition.extract.describe_store` on 2 workers, in chunks of
  64 (the old path: 64, 64, 52, so one worker idles through the last) against the balanced
  chunks (4 x 45), REPEATS times, alternated: the span of 2 workers (the busier one's CPU
  seconds, chunks dealt in order to the first free worker, as joblib does), from each chunk's
  CPU time on one core, so the load of other processes hardly moves it; then the stage's own
  describe_store on 2 workers against the old chunks: the same features?
* the pad model and its mask (every ``describe`` of the configured ``robust`` chain:
  ``recognize_features``, ``recognize_search``, ``recognize_robustness``): ``fit_pad`` then
  ``foreground_mask`` (the picture median-filtered twice, the old path) against
  ``fit_pad_foreground`` (once), on CHAIN_IMAGES images of the recognition store, REPEATS
  times: the same masks?
* one feature (``recognize_robustness``: its chosen ROI-HOG): ``describe`` of the same images
  with EFD and ROI-HOG (the old path) against ROI-HOG alone: the same ROI-HOG?

Needs ``data/recognition`` (``recognize_features``) and ``data/segmentation/set``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import cv2
import numpy as np
from omegaconf import OmegaConf
from skimage.segmentation import (
    inverse_gaussian_gradient,
    morphological_chan_vese,
    morphological_geodesic_active_contour,
)
from sklearn.multiclass import OneVsRestClassifier
from sklearn.pipeline import Pipeline
from sklearn.preprocessing import StandardScaler
from sklearn.svm import SVC
from threadpoolctl import threadpool_limits

from rsn.imagestore import ImageStore
from rsn.recognition.background import fit_pad, fit_pad_foreground, foreground_mask
from rsn.recognition.cache import input_store, read_features, read_index
from rsn.recognition.chain import describe
from rsn.recognition.classifiers import make_classifier
from rsn.recognition.evaluation import grouped_folds
from rsn.recognition.extract import _describe_rows, describe_store
from rsn.recognition.perturb import Perturbation
from rsn.recognition.robustness import robustness_rows
from rsn.recognition.settings import ChainSettings
from rsn.segmentation.baseline_frames import _masks, method_units
from rsn.segmentation.baselines import _discs, _gray, pile_seeds
from rsn.segmentation.folds import frame_assignments
from rsn.segmentation.frames import load_frame
from rsn.segmentation.mayo import mayo_mask
from rsn.segmentation.morphological_snakes import chan_vese_evolution, geodesic_evolution

ROOT = Path(__file__).resolve().parents[1]
FRAMES = 6
STORE_READS = 200
CHAIN_IMAGES = 128
REPEATS = 5


def _cpu(function, *args):
    start = time.process_time()
    result = function(*args)
    return time.process_time() - start, result


def _row(name: str, old: float, new: float, same: bool) -> None:
    print(f"{name:34s} old {old:7.2f} s  new {new:7.2f} s  {old / new:5.1f} x  same: {same}")


def _fit_predict(model, x_fit: np.ndarray, y_fit: np.ndarray, x_test: np.ndarray) -> np.ndarray:
    return model.fit(x_fit, y_fit).predict(x_test)


def _svm_fits(cfg) -> None:
    cache = ROOT / cfg.paths.recognition
    index, features = read_index(cache), read_features(cache)
    labels = index["cls"].to_numpy()
    train, test = grouped_folds(
        labels, index["group"].to_numpy(), folds=int(cfg.recognition.folds), seed=int(cfg.seed)
    )[0]
    for feature, values in features.items():
        usable = np.isfinite(values).all(axis=1)
        fit_rows, test_rows = train[usable[train]], test[usable[test]]
        data = (
            values[fit_rows].astype(np.float64),
            labels[fit_rows],
            values[test_rows].astype(np.float64),
        )
        for kernel in ("linear", "rbf"):
            old_model = Pipeline(
                [
                    ("standardise", StandardScaler()),
                    ("classify", OneVsRestClassifier(SVC(kernel=kernel))),
                ]
            )
            old, expected = _cpu(_fit_predict, old_model, *data)
            new, got = _cpu(_fit_predict, make_classifier(f"{kernel}_svm", random_state=0), *data)
            name = f"{feature} ({values.shape[1]}) {kernel} SVM, fold 0"
            _row(name, old, new, bool((expected == got).all()))


def _trace(evolve, image: np.ndarray, initial: np.ndarray, options: dict) -> list[np.ndarray]:
    levels: list[np.ndarray] = []
    evolve(image, initial.copy(), options, lambda level_set: levels.append(level_set.copy()))
    return levels


def _skimage_geodesic(edges, initial, options, record) -> None:
    morphological_geodesic_active_contour(
        edges,
        max(options["checkpoints"]),
        initial,
        smoothing=options["smoothing"],
        threshold="auto",
        balloon=options["balloon"],
        iter_callback=record,
    )


def _fast_geodesic(edges, initial, options, record) -> None:
    geodesic_evolution(
        edges,
        initial,
        iterations=max(options["checkpoints"]),
        smoothing=options["smoothing"],
        balloon=options["balloon"],
        callback=record,
    )


def _skimage_chan_vese(gray, initial, options, record) -> None:
    morphological_chan_vese(
        gray,
        max(options["checkpoints"]),
        init_level_set=initial,
        smoothing=options["smoothing"],
        lambda1=options["lambda1"],
        lambda2=options["lambda2"],
        iter_callback=record,
    )


def _fast_chan_vese(gray, initial, options, record) -> None:
    chan_vese_evolution(
        gray,
        initial,
        iterations=max(options["checkpoints"]),
        smoothing=options["smoothing"],
        lambda1=options["lambda1"],
        lambda2=options["lambda2"],
        callback=record,
    )


_SNAKES = {
    "geodesic": (_skimage_geodesic, _fast_geodesic),
    "chan_vese": (_skimage_chan_vese, _fast_chan_vese),
}


def _snakes(cfg) -> None:
    store = ImageStore(ROOT / cfg.paths.segmentation_set)
    subset = np.flatnonzero(frame_assignments(store.index, cfg)["baseline"].to_numpy())
    options = OmegaConf.to_container(cfg.segmentation.baselines.snake)
    scale = float(options["scale"])
    totals = {kind: [0.0, 0.0, True] for kind in _SNAKES}
    settings = OmegaConf.to_container(cfg.segmentation)
    parametric = next(
        unit
        for unit in method_units("snake", settings["baselines"]["snake"])
        if unit["kind"] == "parametric"
    )
    unchanged = 0.0
    for sample in subset[:FRAMES]:
        frame = load_frame(store, int(sample))
        mayo = mayo_mask(frame.depth, **settings["mayo"])
        unchanged += _cpu(_masks, frame, mayo, parametric, 0)[0]
        color = cv2.resize(frame.color, None, fx=scale, fy=scale, interpolation=cv2.INTER_AREA)
        seeds = np.floor(pile_seeds(frame.pile) * scale).astype(np.int64)
        gray = _gray(color)
        for kind, (old_path, new_path) in _SNAKES.items():
            candidate = options["candidates"][kind]
            initial = _discs(gray.shape, seeds, candidate["seed_radius"] * scale).astype(np.int8)
            image = (
                inverse_gaussian_gradient(gray, alpha=candidate["alpha"], sigma=candidate["sigma"])
                if kind == "geodesic"
                else gray
            )
            old, expected = _cpu(_trace, old_path, image, initial, candidate)
            new, got = _cpu(_trace, new_path, image, initial, candidate)
            same = len(expected) == len(got) and all(
                (a == b).all() for a, b in zip(expected, got, strict=False)
            )
            totals[kind][0] += old
            totals[kind][1] += new
            totals[kind][2] &= same
    for kind, (old, new, same) in totals.items():
        _row(f"{kind} snake, {FRAMES} frames", old, new, same)
    _row(f"parametric snake, {FRAMES} frames", unchanged, unchanged, True)


def _old_get(store: ImageStore, i: int, field: str) -> np.ndarray:
    height, width = (int(v) for v in store.index.loc[i, ["height", "width"]])
    channels = store.fields[field]
    start = store._starts[i] * channels
    flat = store._arrays[field][start : start + height * width * channels]
    return flat.reshape((height, width, channels) if channels > 1 else (height, width))


def _read_all(get, store: ImageStore) -> list[np.ndarray]:
    return [get(store, i, field) for i in range(STORE_READS) for field in store.fields]


def _store_lookups(cfg) -> None:
    store = ImageStore(ROOT / cfg.paths.segmentation_set)
    old, expected = _cpu(_read_all, _old_get, store)
    new, got = _cpu(_read_all, ImageStore.get, store)
    same = all((a == b).all() and a.shape == b.shape for a, b in zip(expected, got, strict=True))
    _row(f"store reads, {len(got)} arrays", old, new, same)


def _timed_rows(store: str, settings, rows: list[int], transform) -> float:
    start = time.process_time()
    _describe_rows(store, settings, rows, transform, ("roi_hog",))
    return time.process_time() - start


def _makespan(chunk_seconds: list[float], workers: int = 2) -> float:
    # Each chunk goes to the first free worker, in order, as joblib dispatches them.
    busy = [0.0] * workers
    for seconds in chunk_seconds:
        busy[busy.index(min(busy))] += seconds
    return max(busy)


def _describe_chunks(cfg) -> None:
    index = read_index(ROOT / cfg.paths.recognition)
    grid = cfg.recognition.robustness
    rows = robustness_rows(
        index["group"].to_numpy(), per_original=int(grid.images_per_original), seed=int(cfg.seed)
    ).tolist()
    settings = ChainSettings.from_config(cfg.recognition)
    store = str(ROOT / input_store(cfg))
    transform = Perturbation("blur", 2.0, int(cfg.seed))
    new_size = -(-len(rows) // 4)  # describe_store's chunk on 2 workers
    old = new = 0.0
    for _ in range(REPEATS):  # alternated: the machine's load drifts
        for size in (64, new_size):
            seconds = [
                _timed_rows(store, settings, rows[start : start + size], transform)
                for start in range(0, len(rows), size)
            ]
            if size == 64:
                old += _makespan(seconds)
            else:
                new += _makespan(seconds)
    got = describe_store(store, settings, jobs=2, rows=rows, transform=transform)
    expected = [
        d
        for start in range(0, len(rows), 64)
        for d in _describe_rows(store, settings, rows[start : start + 64], transform, ("roi_hog",))
    ]
    same = all(
        np.array_equal(a.features["roi_hog"], b.features["roi_hog"], equal_nan=True)
        for a, b in zip(expected, got, strict=True)
    )
    _row(f"blur 2 cell, {len(rows)} x {REPEATS}, 2-worker span", old, new, same)


def _masks_twice(images: list[np.ndarray], settings) -> list[np.ndarray]:
    masks = []
    for _ in range(REPEATS):
        for image in images:
            model = fit_pad(image, settings)
            masks.append(foreground_mask(model, image, smooth_px=settings.smooth_px))
    return masks


def _masks_once(images: list[np.ndarray], settings) -> list[np.ndarray]:
    return [fit_pad_foreground(image, settings)[1] for _ in range(REPEATS) for image in images]


def _pad_masks(cfg) -> None:
    store = ImageStore(ROOT / input_store(cfg))
    step = max(1, len(store) // CHAIN_IMAGES)
    images = [np.ascontiguousarray(store.get(i, "image")) for i in range(0, len(store), step)]
    settings = ChainSettings.from_config(cfg.recognition).background
    old, expected = _cpu(_masks_twice, images, settings)
    new, got = _cpu(_masks_once, images, settings)
    same = all(np.array_equal(a, b) for a, b in zip(expected, got, strict=True))
    _row(f"pad model + mask ({settings.method}), {len(got)}", old, new, same)


def _described(images: list[np.ndarray], settings, features: tuple[str, ...]) -> list:
    return [describe(image, settings, features=features) for image in images]


def _one_feature(cfg) -> None:
    store = ImageStore(ROOT / input_store(cfg))
    step = max(1, len(store) // CHAIN_IMAGES)
    images = [np.ascontiguousarray(store.get(i, "image")) for i in range(0, len(store), step)]
    settings = ChainSettings.from_config(cfg.recognition)
    old = new = 0.0
    same = True
    for _ in range(REPEATS):
        seconds, expected = _cpu(_described, images, settings, ("efd", "roi_hog"))
        old += seconds
        seconds, got = _cpu(_described, images, settings, ("roi_hog",))
        new += seconds
        same &= all(
            np.array_equal(a.features["roi_hog"], b.features["roi_hog"], equal_nan=True)
            for a, b in zip(expected, got, strict=True)
        )
    _row(f"describe ROI-HOG alone, {len(images)} x {REPEATS}", old, new, same)


_ROWS = {
    "store": _store_lookups,
    "chunks": _describe_chunks,
    "pad": _pad_masks,
    "feature": _one_feature,
    "snakes": _snakes,
    "svm": _svm_fits,
}


def main() -> None:
    """``python bench/bench_speed.py [ROW ...]``: the rows named (keys of ``_ROWS``), or all."""
    cv2.setNumThreads(1)
    threadpool_limits(1)
    cfg = OmegaConf.load(ROOT / "params.yaml")
    names = sys.argv[1:] or list(_ROWS)
    unknown = set(names) - set(_ROWS)
    if unknown:
        raise SystemExit(f"bench_speed: unknown rows {sorted(unknown)}; use {list(_ROWS)}")
    print("CPU seconds of one core, old path vs new, same run")
    for name in names:
        _ROWS[name](cfg)


if __name__ == "__main__":
    main()

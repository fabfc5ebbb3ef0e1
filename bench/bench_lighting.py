"""The foreground under the light of a robot cell: ``robust`` (today's) against ``shading`` and
``chromatic`` (the shadow-aware candidates).

On the published recognition set, read from the dataset's zip (``$RSN_DATASET_MIRROR``, no
pipeline stage needed), its groups the published originals (``Y // 32`` of ``X_Y.jpg``; the
eleven duplicate pairs the stage merges are not merged here). For each background method
(:mod:`rsn.recognition.background`) and every lighting cell of
``recognition.robustness.perturbations`` (:data:`rsn.recognition.perturb.LIGHTING`):

* mask IoU: the foreground mask of the lit test image against the same method's mask of the
  clean image (mean and 10th percentile), and the new clean mask against the old one;
* accuracy: ROI-HOG + RBF SVM in grouped ``recognition.folds``-fold CV, one model per fold
  fitted on the clean images of the training folds (TRAIN_VARIANTS variants of each original,
  fewer than the stage's 32 to keep the bench short), scored on TEST_VARIANTS lit variants of
  each test original (not found = wrong, counted apart), with a 95 % group-bootstrap interval;
* cost: background model + ``locate`` + ROI-HOG per image, one core, the ratio of each
  method to ``robust`` in this run (on this data set all are fitted per image), on clean
  images and under a hard shadow; ``--cost`` measures it alone.

``--methods a,b`` scores those methods only (``robust`` is always timed, the cost's base).
``--fidelity`` measures, without a label, how close the lit chain comes to the clean one, per
lighting cell and method: the lit mask's precision and recall against the clean image's mask, and
the distance of the lit image's ROI-HOG from the clean image's, cut with the clean mask (the
scene's share) and with its own (the chain's); ``clean relit`` is a clean picture relit with the
gate forced open (relighting's own floor). The design choices of ``chromatic`` are read off it.
``--decompose`` tells, per lighting cell and method, where the errors come from: the accuracy
with the lit image's mask and scene (the chain as it is), with the clean image's mask and the lit
scene (the relighting's share), and with the lit mask and the clean scene (the mask's share).
``--calibrate`` prints, on CLEAN images only, the statistics ``chromatic``'s parameters are
read off (``conf/recognition/paper.yaml``): the share of the pad and of the robust mask beyond
each chromatic bound, the share of a picture on an edge of its light at each tolerance, the
share of the robust mask the nearness bound removes, and the IoU of a
clean picture relit (the gate forced open) with its robust mask at each variance scale.
"""

from __future__ import annotations

import contextlib
import os
import statistics
import sys
import time
import zipfile
from collections.abc import Callable, Iterator
from dataclasses import replace
from pathlib import Path

import cv2
import numpy as np
from omegaconf import OmegaConf
from threadpoolctl import threadpool_limits

from rsn.dataset.archive import MIRROR_ENV
from rsn.recognition import background
from rsn.recognition.background import fit_pad_scene
from rsn.recognition.bootstrap import accuracy_interval, group_weights
from rsn.recognition.chain import describe, locate, roi_features
from rsn.recognition.evaluation import NOT_FOUND, fit_predict, grouped_folds
from rsn.recognition.features import to_gray
from rsn.recognition.pad_fit import (
    chroma_distortion,
    chroma_reference,
    content_box,
    light_edges,
    pad_light,
)
from rsn.recognition.perturb import LIGHTING, Perturbation
from rsn.recognition.robustness import with_method
from rsn.recognition.roi import NoForegroundError, extract_roi
from rsn.recognition.settings import ChainSettings
from rsn.seeding import int_seed

ROOT = Path(__file__).resolve().parents[1]
METHODS = ("robust", "shading", "chromatic")
# Variants of each published original (of 32): every 4th trains, two others are lit for tests.
TRAIN_VARIANTS = tuple(range(0, 32, 4))
TEST_VARIANTS = (5, 18)
REPEATS, COST_IMAGES = 5, 100


def _published(zip_path: Path) -> dict[tuple[int, int], np.ndarray]:
    images = {}
    with zipfile.ZipFile(zip_path) as archive:
        for name in archive.namelist():
            parts = name.split("/")
            if len(parts) < 2 or parts[-2] != "images" or not parts[-1].endswith(".jpg"):
                continue
            if "instrument_recognition_dataset" not in parts:
                continue
            cls, y = (int(v) for v in parts[-1][:-4].split("_"))
            if y % 32 in TRAIN_VARIANTS + TEST_VARIANTS:
                data = np.frombuffer(archive.read(name), np.uint8)
                images[(cls, y)] = cv2.imdecode(data, cv2.IMREAD_COLOR)
    return images


def _iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.count_nonzero((a > 0) | (b > 0))
    return np.count_nonzero((a > 0) & (b > 0)) / union if union else 1.0


def main() -> None:
    cv2.setNumThreads(1)
    threadpool_limits(1)
    cfg = OmegaConf.load(ROOT / "params.yaml")
    os.chdir(ROOT)
    zip_path = Path(os.environ.get(MIRROR_ENV, ""))
    if not zip_path.is_file():
        sys.exit(f"set {MIRROR_ENV} to the dataset's zip (Surgical-Instrument-Dataset-master.zip)")
    base = ChainSettings.from_config(cfg.recognition)
    seed = int(cfg.seed)
    cells = [
        (kind, float(level))
        for kind, levels in cfg.recognition.robustness.perturbations.items()
        if kind in LIGHTING
        for level in levels
    ]
    arguments = sys.argv[1:]
    methods = METHODS
    if "--methods" in arguments:
        methods = tuple(arguments[arguments.index("--methods") + 1].split(","))
    images = _published(zip_path)
    keys = sorted(images)
    tests = [images[key] for key in keys if key[1] % 32 in TEST_VARIANTS]
    if "--cost" in arguments:
        # The cost alone (the masks and accuracies do not depend on how fast they are made).
        _cost(base, tests, seed, methods)
        return
    if "--calibrate" in arguments:
        _calibrate(base, tests)
        return
    labels = np.array([cls for cls, _ in keys])
    groups = np.array([cls * 100 + y // 32 for cls, y in keys])
    is_test = np.array([y % 32 in TEST_VARIANTS for _, y in keys])
    test_rows = np.flatnonzero(is_test)
    splits = grouped_folds(labels, groups, folds=int(cfg.recognition.folds), seed=seed)
    weights = group_weights(
        groups[test_rows], resamples=int(cfg.recognition.bootstrap.resamples), seed=seed
    )

    def scored(features: np.ndarray) -> np.ndarray:
        predicted = np.full(len(keys), NOT_FOUND)
        for fold, (train, test) in enumerate(splits):
            fit_rows = train[~is_test[train]]
            state = int_seed(seed, "recognition-classifier", "rbf_svm", fold)
            test = test[is_test[test]]
            predicted[test] = fit_predict(
                "rbf_svm", features, labels, fit_rows, test, random_state=state
            )
        return predicted[test_rows]

    if "--fidelity" in arguments:
        _fidelity(base, methods, [images[keys[row]] for row in test_rows], test_rows, cells, seed)
        return
    if "--decompose" in arguments:
        _decompose(base, methods, images, keys, cells, seed, scored, labels[test_rows])
        return
    print(
        f"{len(keys)} published images ({len(TRAIN_VARIANTS)} training + {len(TEST_VARIANTS)} "
        f"test variants of {len(np.unique(groups))} originals), {cfg.recognition.folds}-fold "
        f"grouped CV, ROI-HOG + RBF SVM, one core"
    )

    results, clean_masks = {}, {}
    for method in methods:
        settings = with_method(base, method)

        def roi_hog(image, s=settings):
            return describe(image, s, features=("roi_hog",)).features["roi_hog"]

        start = time.perf_counter()
        clean = np.stack([roi_hog(images[key]) for key in keys])
        masks = {row: locate(images[keys[row]], None, settings).mask for row in test_rows}
        clean_masks[method] = masks
        table = {}
        for kind, level in cells:
            lit = Perturbation(kind, level, seed)
            features, ious = clean.copy(), []
            for row in test_rows:
                image = lit(images[keys[row]], int(row))
                description = describe(image, settings, features=("roi_hog",))
                features[row] = description.features["roi_hog"]
                ious.append(_iou(locate(image, None, settings).mask, masks[row]))
            table[(kind, level)] = (features, np.array(ious))
        table[("clean", 0.0)] = (clean, np.ones(len(test_rows)))
        results[method] = table
        print(f"  {method}: features and masks in {time.perf_counter() - start:.0f} s")

    print(
        "\n| cell | "
        + " | ".join(f"mask IoU {m} (mean / p10)" for m in methods)
        + " | "
        + " | ".join(f"accuracy {m} [95 %] (not found)" for m in methods)
        + " |"
    )
    print("|" + " --- |" * (1 + 2 * len(methods)))
    for cell in [("clean", 0.0), *cells]:
        row = [f"{cell[0]} {cell[1]:g}" if cell[0] != "clean" else "clean"]
        accuracies = []
        for method in methods:
            features, ious = results[method][cell]
            row.append(f"{ious.mean():.3f} / {np.quantile(ious, 0.1):.3f}")
            predicted = scored(features)
            correct = predicted == labels[test_rows]
            ci = accuracy_interval(correct, groups[test_rows], weights)
            accuracies.append(
                f"{correct.mean():.3f} [{ci['low']:.3f}, {ci['high']:.3f}] "
                f"({np.count_nonzero(predicted == NOT_FOUND)})"
            )
        print("| " + " | ".join(row + accuracies) + " |")
    if "robust" in clean_masks:
        for method in methods:
            if method == "robust":
                continue
            agreement = [_iou(clean_masks[method][r], clean_masks["robust"][r]) for r in test_rows]
            print(
                f"\nclean masks, {method} against robust: IoU mean {np.mean(agreement):.3f}, "
                f"p10 {np.quantile(agreement, 0.1):.3f}"
            )

    _cost(base, tests, seed, methods)


def _fidelity(
    base: ChainSettings,
    methods: tuple[str, ...],
    images: list[np.ndarray],
    rows: np.ndarray,
    cells: list[tuple[str, float]],
    seed: int,
) -> None:
    # Label-free: the lit chain against the clean chain of the same image (test images only;
    # each lit by its row's seed, as in the accuracy table).
    print(
        "| cell | method | mask precision | mask recall | HOG distance, clean mask (p90) "
        "| HOG distance, own mask (p90) |"
    )
    print("|" + " --- |" * 6)
    for method in methods:
        settings = with_method(base, method)
        clean = [fit_pad_scene(image, settings.background) for image in images]
        length = settings.features.roi_hog.length
        reference = [_roi_hog(scene, mask, settings, length) for _, mask, scene in clean]
        with _every_picture_relit():
            relit_clean = [fit_pad_scene(image, settings.background)[2] for image in images]
        floor = [
            np.linalg.norm(_roi_hog(scene, mask, settings, length) - ref)
            for scene, (_, mask, _), ref in zip(relit_clean, clean, reference, strict=True)
        ]
        floor_text = f"{np.mean(floor):.3f} ({np.quantile(floor, 0.9):.3f})"
        print(f"| clean relit | {method} | | | {floor_text} | |")
        for kind, level in cells:
            lit = Perturbation(kind, level, seed)
            precision, recall, scene_distance, own_distance = [], [], [], []
            for row, image, (_, clean_mask, _), ref in zip(
                rows, images, clean, reference, strict=True
            ):
                _, mask, scene = fit_pad_scene(lit(image, int(row)), settings.background)
                if mask.shape != clean_mask.shape:
                    # The light moved the picture's content box (never seen on these cells).
                    raise SystemExit(f"{kind} {level:g}: test image {row} changed its picture size")
                both = np.count_nonzero((mask > 0) & (clean_mask > 0))
                precision.append(both / max(np.count_nonzero(mask), 1))
                recall.append(both / max(np.count_nonzero(clean_mask), 1))
                scene_distance.append(
                    np.linalg.norm(_roi_hog(scene, clean_mask, settings, length) - ref)
                )
                own_distance.append(np.linalg.norm(_roi_hog(scene, mask, settings, length) - ref))
            print(
                f"| {kind} {level:g} | {method} | {np.mean(precision):.3f} | {np.mean(recall):.3f} "
                f"| {np.mean(scene_distance):.3f} ({np.quantile(scene_distance, 0.9):.3f}) "
                f"| {np.nanmean(own_distance):.3f} ({np.nanquantile(own_distance, 0.9):.3f}) |"
            )


def _decompose(
    base: ChainSettings,
    methods: tuple[str, ...],
    images: dict[tuple[int, int], np.ndarray],
    keys: list[tuple[int, int]],
    cells: list[tuple[str, float]],
    seed: int,
    scored: Callable[[np.ndarray], np.ndarray],
    truth: np.ndarray,
) -> None:
    # The ROI-HOG of a lit test image cut from each pairing of (lit or clean) mask and scene;
    # training images keep their clean features.
    pairings = ("lit mask, lit scene", "clean mask, lit scene", "lit mask, clean scene")
    print("| cell | method | " + " | ".join(pairings) + " |")
    print("|" + " --- |" * (2 + len(pairings)))
    test_rows = [row for row, key in enumerate(keys) if key[1] % 32 in TEST_VARIANTS]
    for method in methods:
        settings = with_method(base, method)
        clean = np.stack(
            [
                describe(images[key], settings, features=("roi_hog",)).features["roi_hog"]
                for key in keys
            ]
        )
        clean_cuts = {
            row: fit_pad_scene(images[keys[row]], settings.background)[1:] for row in test_rows
        }
        for kind, level in cells:
            lit = Perturbation(kind, level, seed)
            features = {pairing: clean.copy() for pairing in pairings}
            for row in test_rows:
                _, mask, scene = fit_pad_scene(lit(images[keys[row]], row), settings.background)
                clean_mask, clean_scene = clean_cuts[row]
                cuts = ((mask, scene), (clean_mask, scene), (mask, clean_scene))
                for pairing, (cut_mask, cut_scene) in zip(pairings, cuts, strict=True):
                    features[pairing][row] = _roi_hog(cut_scene, cut_mask, settings, clean.shape[1])
            accuracies = [
                f"{np.mean(scored(features[pairing]) == truth):.3f}" for pairing in pairings
            ]
            print(f"| {kind} {level:g} | {method} | " + " | ".join(accuracies) + " |")


def _roi_hog(
    scene: np.ndarray, mask: np.ndarray, settings: ChainSettings, length: int
) -> np.ndarray:
    # chain.describe's ROI-HOG, from a given mask and scene (NaN: nothing found).
    try:
        roi = extract_roi(to_gray(scene), mask, **settings.roi.options())
    except NoForegroundError:
        return np.full(length, np.nan)
    return roi_features(roi.image, roi.upright_contour, settings.features, names=("roi_hog",))[
        "roi_hog"
    ]


def _calibrate(base: ChainSettings, images: list[np.ndarray]) -> None:
    # chromatic's parameters, read off clean pictures (never a lit one, never an accuracy).
    settings = with_method(base, "chromatic")
    bg = settings.background
    robust = [locate(image, None, with_method(base, "robust")).mask > 0 for image in images]
    distortions, lights = [], []
    for image in images:
        top, bottom, left, right = content_box(image)
        picture = cv2.medianBlur(image[top:bottom, left:right], bg.denoise_px)
        centre, spread = chroma_reference(picture, step_px=bg.fit_step_px)
        distortions.append(chroma_distortion(picture, centre, spread))
        lights.append(pad_light(picture, window_px=bg.shading_window_px, scale=bg.shading_scale))
    print(f"{len(images)} clean test images, chromaticity against the pad's (robust sigmas):")
    for sigmas in (3.0, 4.0, 5.0, 6.0, 8.0):
        pad = np.mean([np.mean(d[~m] > sigmas) for d, m in zip(distortions, robust, strict=True)])
        steel = np.mean([np.mean(d[m] > sigmas) for d, m in zip(distortions, robust, strict=True)])
        print(f"  beyond {sigmas:g}: pad {pad:.4f}, robust mask {steel:.3f}")
    for tolerance in (0.05, 0.1, 0.2):
        on_edges = [
            np.mean(light_edges(light, tolerance=tolerance, size_hw=d.shape))
            for light, d in zip(lights, distortions, strict=True)
        ]
        print(
            f"  on an edge of the light at tolerance {tolerance:g}: mean {np.mean(on_edges):.4f}, "
            f"p90 {np.quantile(on_edges, 0.9):.4f} of the picture"
        )
    for near_px in (2, 3, 4, 5, 6, 8):
        # The nearness bound alone: the edge rule off (a tolerance no light reaches).
        evidence = background.ChromaEvidence(
            np.zeros(2, np.float32),
            np.ones(2, np.float32),
            exclude_sigmas=0.0,
            near_sigmas=bg.chroma_near_sigmas,
            near_px=near_px,
            clip_sigmas=bg.chroma_clip_sigmas,
            edge_tolerance=1.0,
        )
        removed = [
            np.count_nonzero(m & (evidence.near(d, light) == 0)) / max(np.count_nonzero(m), 1)
            for d, light, m in zip(distortions, lights, robust, strict=True)
        ]
        print(
            f"  robust mask beyond {near_px} px of evidence ({bg.chroma_near_sigmas:g} sigmas): "
            f"mean {np.mean(removed):.4f}, p90 {np.quantile(removed, 0.9):.4f}"
        )
    with _every_picture_relit():
        for scale in (1.0, 1.5, 2.0, 2.5, 3.0, 4.0):
            scaled = replace(settings, background=replace(bg, chroma_variance_scale=scale))
            agreement = [
                _iou(locate(image, None, scaled).mask, m)
                for image, m in zip(images, robust, strict=True)
            ]
            print(
                f"  variance scale {scale:g}: relit clean mask against robust's, IoU mean "
                f"{np.mean(agreement):.3f}, p10 {np.quantile(agreement, 0.1):.3f}"
            )


@contextlib.contextmanager
def _every_picture_relit() -> Iterator[None]:
    # The relighting gate forced open: a clean picture is relit as a shadowed one would be.
    gate = background.unexplained
    background.unexplained = lambda *args, **kwargs: 1.0
    try:
        yield
    finally:
        background.unexplained = gate


def _cost(
    base: ChainSettings, images: list[np.ndarray], seed: int, methods: tuple[str, ...]
) -> None:
    # On clean images (``shading`` keeps the robust model after its test) and under a hard
    # shadow of darkening 0.4 (``shading`` relights).
    clean = images[:COST_IMAGES]
    shadow = Perturbation("shadow_hard", 0.4, seed)
    shadowed = [shadow(image, row) for row, image in enumerate(clean)]
    for name, batch in (("clean", clean), ("shadowed (hard 0.4)", shadowed)):
        order = ("robust", *(m for m in methods if m != "robust"))
        settings = {method: with_method(base, method) for method in order}
        passes = {method: [] for method in order}
        for _ in range(REPEATS):
            # Interleaved image by image, so a change of the machine's load meets every method.
            spent = dict.fromkeys(order, 0.0)
            for image in batch:
                for method in order:
                    start = time.perf_counter()
                    describe(image, settings[method], features=("roi_hog",))
                    spent[method] += time.perf_counter() - start
            for method in order:
                passes[method].append(spent[method] / len(batch))
        cost = {method: 1e3 * statistics.median(passes[method]) for method in order}
        print(
            f"cost per image (model + locate + ROI-HOG, {len(batch)} {name} images, one core, "
            f"interleaved): "
            + ", ".join(
                f"{m} {ms:.2f} ms (ratio {ms / cost['robust']:.2f})" for m, ms in cost.items()
            )
        )


if __name__ == "__main__":
    main()

"""Robustness of the trained model and the chain to the camera's framing, exposure, focus and
the light of a robot cell (shadows, gradients, highlights, colour).

Protocol (stage ``recognize_robustness``):

* the images: ``images_per_original`` variants of every original (a seeded draw), each
  perturbed by every cell (kind, strength) of the grid (:mod:`rsn.recognition.perturb`), and
  clean; the model never sees a perturbed image;
* the model: the chosen feature and classifier, fitted on the clean images of the training
  folds of the same grouped folds as ``recognize_evaluate``, and scored on the test fold's
  perturbed images: accuracy (not found = wrong), agreement with the same model's prediction
  on the clean image, and the counts of images where no instrument was found and where one
  was found but misclassified;
* every background method of ``candidates`` is scored so (the table before and after), and
  one is CHOSEN per outer fold on its training folds only: an inner grouped CV of the training
  folds scores each candidate over the whole grid (mean accuracy of the inner validation
  images over the clean and every perturbed cell), and the best goes to the test fold. The
  chosen method's table is the nested estimate: no test fold took part in any choice.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from joblib import Parallel, delayed

from rsn.recognition.bootstrap import accuracy_interval, group_weights
from rsn.recognition.evaluation import NOT_FOUND, fit_predict, grouped_folds
from rsn.recognition.extract import describe_store
from rsn.recognition.perturb import Perturbation
from rsn.recognition.settings import ChainSettings
from rsn.seeding import int_seed

CLEAN = ("clean", 0)


@dataclass(frozen=True)
class MethodFeatures:
    """One background method's features: ``clean`` ``(N, D)`` for every image of the store and
    ``cells[(kind, strength_index)]`` ``(n, D)`` for the robustness images (NaN = not found)."""

    clean: np.ndarray
    cells: dict[tuple[str, int], np.ndarray]


def with_method(settings: ChainSettings, method: str) -> ChainSettings:
    """`settings` with the background method replaced."""
    return replace(settings, background=replace(settings.background, method=method))


def method_features(
    store: str | Path,
    settings: ChainSettings,
    feature: str,
    rows: np.ndarray,
    strengths: Mapping[str, Sequence[float]],
    *,
    clean: np.ndarray | None,
    seed: int,
    jobs: int,
) -> MethodFeatures:
    """`feature` of every clean image of `store` (unless given as `clean`) and of the images
    `rows` under every cell of `strengths`, through the chain of `settings`."""
    method = settings.background.method

    def computed(label: str, **options: Any) -> np.ndarray:
        descriptions = describe_store(
            store, settings, jobs=jobs, features=(feature,), label=label, **options
        )
        return np.stack([d.features[feature] for d in descriptions])

    if clean is None:
        clean = computed(f"{method} clean")
    cells = {
        (kind, k): computed(
            f"{method} {kind} {level:g}", rows=rows, transform=Perturbation(kind, level, seed)
        )
        for kind, levels in strengths.items()
        for k, level in enumerate(levels)
    }
    return MethodFeatures(clean=clean, cells=cells)


def robustness_rows(groups: np.ndarray, *, per_original: int, seed: int) -> np.ndarray:
    """Sorted rows: `per_original` images (a seeded draw) of every group."""
    rng = np.random.default_rng(int_seed(seed, "recognition-robustness-rows"))
    picked = []
    for group in np.unique(groups):
        members = np.flatnonzero(groups == group)
        picked.append(rng.choice(members, size=min(per_original, len(members)), replace=False))
    return np.sort(np.concatenate(picked))


def _predict_cells(
    classifier: str,
    data: MethodFeatures,
    labels: np.ndarray,
    rows: np.ndarray,
    train: np.ndarray,
    test_positions: np.ndarray,
    random_state: int,
) -> dict[tuple[str, int], np.ndarray]:
    # One fit on the clean training rows; predictions for the robustness images at
    # `test_positions` (positions into `rows`) under every cell and clean.
    stacked = {CLEAN: data.clean[rows[test_positions]]}
    stacked.update({cell: values[test_positions] for cell, values in data.cells.items()})
    keys = list(stacked)
    blocks = [stacked[key] for key in keys]
    features = np.concatenate([data.clean[train], *blocks])
    n_train = len(train)
    all_labels = np.concatenate([labels[train], np.zeros(sum(len(b) for b in blocks), int)])
    predicted = fit_predict(
        classifier,
        features,
        all_labels,
        np.arange(n_train),
        np.arange(n_train, len(features)),
        random_state=random_state,
    )
    out, start = {}, 0
    for key, block in zip(keys, blocks, strict=True):
        out[key] = predicted[start : start + len(block)]
        start += len(block)
    return out


def evaluate_grid(
    features: Mapping[str, MethodFeatures],
    labels: np.ndarray,
    groups: np.ndarray,
    rows: np.ndarray,
    *,
    classifier: str,
    folds: int,
    inner_folds: int,
    seed: int,
    jobs: int,
) -> dict[str, Any]:
    """Predictions of every method and of the nested choice for every robustness image and cell.

    Parameters
    ----------
    features : {method: MethodFeatures}
        In the order of preference on ties.
    labels, groups : (N,) int
        Of every image of the store.
    rows : (n,) int
        The robustness images (rows of the store).
    classifier : str, keyword-only
    folds : int, keyword-only
        The outer grouped folds (as ``recognize_evaluate``).
    inner_folds : int, keyword-only
        The grouped folds of each outer training part that choose the method.
    seed : int, keyword-only
    jobs : int, keyword-only

    Returns
    -------
    dict
        ``predicted[method][cell]`` ``(n,)`` and ``chosen_predicted[cell]`` ``(n,)`` int
        (:data:`NOT_FOUND` where nothing was found), ``chosen`` (method per outer fold) and
        ``inner_scores`` (per outer fold, per method: the inner criterion).
    """
    methods = list(features)
    splits = grouped_folds(labels, groups, folds=folds, seed=seed)
    in_rows = np.zeros(len(labels), bool)
    in_rows[rows] = True
    position = np.full(len(labels), -1)
    position[rows] = np.arange(len(rows))
    tasks = []
    for fold, (train, test) in enumerate(splits):
        test_positions = position[test[in_rows[test]]]
        for method in methods:
            state = int_seed(seed, "recognition-classifier", classifier, fold)
            tasks.append((("outer", fold, method, -1), train, test_positions, state))
            inner = grouped_folds(
                labels[train], groups[train], folds=inner_folds, seed=int_seed(seed, "inner", fold)
            )
            for k, (inner_train, inner_test) in enumerate(inner):
                fit_rows, scored = train[inner_train], train[inner_test]
                tasks.append(
                    (
                        ("inner", fold, method, k),
                        fit_rows,
                        position[scored[in_rows[scored]]],
                        state,
                    )
                )
    outputs = Parallel(n_jobs=jobs)(
        delayed(_predict_cells)(classifier, features[key[2]], labels, rows, train, positions, state)
        for key, train, positions, state in tasks
    )
    row_labels = labels[rows]
    predicted = {m: {} for m in methods}
    inner_hits: dict[tuple[int, str], list[float]] = {}
    for (key, _, positions, _), cells in zip(tasks, outputs, strict=True):
        stage, fold, method, _ = key
        if stage == "outer":
            for cell, values in cells.items():
                predicted[method].setdefault(cell, np.full(len(rows), NOT_FOUND))[positions] = (
                    values
                )
        else:
            hits = [np.mean(values == row_labels[positions]) for values in cells.values()]
            inner_hits.setdefault((fold, method), []).append(float(np.mean(hits)))
    chosen, inner_scores = [], []
    chosen_predicted: dict[tuple[str, int], np.ndarray] = {}
    for fold, (_, test) in enumerate(splits):
        scores = {m: float(np.mean(inner_hits[(fold, m)])) for m in methods}
        best = max(methods, key=lambda m: (scores[m], -methods.index(m)))
        chosen.append(best)
        inner_scores.append(scores)
        positions = position[test[in_rows[test]]]
        for cell, values in predicted[best].items():
            chosen_predicted.setdefault(cell, np.full(len(rows), NOT_FOUND))[positions] = values[
                positions
            ]
    return {
        "predicted": predicted,
        "chosen_predicted": chosen_predicted,
        "chosen": chosen,
        "inner_scores": inner_scores,
    }


def cell_table(
    predicted: Mapping[tuple[str, int], np.ndarray],
    labels: np.ndarray,
    groups: np.ndarray,
    strengths: Mapping[str, Sequence[float]],
    *,
    resamples: int,
    seed: int,
) -> dict[str, Any]:
    """Accuracy (with a group-bootstrap interval), agreement with the clean prediction, and the
    counts of images not found and found but wrong, of each cell; `labels`, `groups` of the
    robustness images."""
    weights = group_weights(groups, resamples=resamples, seed=seed)
    clean = predicted[CLEAN]

    def entry(values: np.ndarray) -> dict[str, Any]:
        correct = values == labels
        return {
            "accuracy": float(np.mean(correct)),
            "ci": accuracy_interval(correct, groups, weights),
            "agreement": float(np.mean(values == clean)),
            "not_found": int(np.count_nonzero(values == NOT_FOUND)),
            # Found but misclassified (a shadow's strip taken for an instrument, say).
            "wrong": int(np.count_nonzero(~correct & (values != NOT_FOUND))),
        }

    return {
        "clean": entry(clean),
        "cells": {
            kind: {_label(level): entry(predicted[(kind, k)]) for k, level in enumerate(levels)}
            for kind, levels in strengths.items()
        },
    }


def goal_check(
    table: Mapping[str, Any],
    *,
    padding_kinds: Sequence[str],
    padding_min: float,
    middle_min: float,
    clean_min: float,
    lighting_kinds: Sequence[str],
    lighting_strongest_min: float,
) -> dict[str, Any]:
    """Whether `table` (:func:`cell_table`) meets the goals: every padding cell at least
    `padding_min`, every other kind's middle strength at least `middle_min`, the strongest
    cell of every lighting kind at least `lighting_strongest_min`, clean at least
    `clean_min`; with the worst cell of each, and the worst middle lighting cell apart."""
    cells = table["cells"]
    padding = [(k, s, v["accuracy"]) for k in padding_kinds for s, v in cells[k].items()]
    middle, lighting_middle, lighting_strongest = [], [], []
    for kind, by_strength in cells.items():
        if kind in padding_kinds:
            continue
        levels = list(by_strength)
        level = levels[len(levels) // 2]
        middle.append((kind, level, by_strength[level]["accuracy"]))
        if kind in lighting_kinds:
            lighting_middle.append(middle[-1])
            lighting_strongest.append((kind, levels[-1], by_strength[levels[-1]]["accuracy"]))
    worst_padding = _lowest(padding)
    worst_middle = _lowest(middle)
    worst_strongest = _lowest(lighting_strongest)
    clean = table["clean"]["accuracy"]
    return {
        "padding_worst": _worst(worst_padding),
        "middle_worst": _worst(worst_middle),
        "lighting_middle_worst": _worst(_lowest(lighting_middle)),
        "lighting_strongest_worst": _worst(worst_strongest),
        "met": bool(
            clean >= clean_min
            and (worst_padding is None or worst_padding[2] >= padding_min)
            and (worst_middle is None or worst_middle[2] >= middle_min)
            and (worst_strongest is None or worst_strongest[2] >= lighting_strongest_min)
        ),
    }


def _lowest(cells: list[tuple[str, str, float]]) -> tuple[str, str, float] | None:
    return min(cells, key=lambda t: t[2]) if cells else None


def _worst(cell: tuple[str, str, float] | None) -> dict[str, Any] | None:
    return None if cell is None else {"kind": cell[0], "strength": cell[1], "accuracy": cell[2]}


def _label(level: float) -> str:
    return f"{level:g}"

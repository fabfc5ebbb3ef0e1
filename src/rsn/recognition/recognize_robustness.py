"""Stage ``recognize_robustness``: the chosen model and the chain under framing, exposure,
focus and lighting perturbations, every background candidate and the nested choice between
them (:mod:`rsn.recognition.robustness`)."""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf

from rsn.io import write_json
from rsn.recognition.cache import input_store, read_features, read_index
from rsn.recognition.figures import robustness_heatmap
from rsn.recognition.robustness import (
    cell_table,
    evaluate_grid,
    goal_check,
    method_features,
    robustness_rows,
    with_method,
)
from rsn.recognition.settings import ChainSettings
from rsn.seeding import int_seed

log = logging.getLogger(__name__)


def chosen_pair(search_json: Path) -> tuple[str, str]:
    """``(feature, classifier)``: the search trial's best feature and its classifier."""
    if not search_json.is_file():
        raise ValueError(f"{search_json}: missing; run stage recognize_search first")
    search = json.loads(search_json.read_text(encoding="utf-8"))
    accuracy = search.get("validation_accuracy")
    if not accuracy or "classifier" not in search:
        raise ValueError(f"{search_json}: no validation_accuracy or classifier")
    return max(accuracy, key=accuracy.get), search["classifier"]


def run(cfg: DictConfig) -> dict[str, Any]:
    """Score the grid; write ``robustness.json`` and ``figures/robustness.png``."""
    rec = cfg.recognition
    grid = rec.robustness
    settings = ChainSettings.from_config(rec)
    reports = Path(cfg.paths.recognition_reports)
    feature, classifier = chosen_pair(reports / "search.json")
    cache = Path(cfg.paths.recognition)
    index = read_index(cache)
    labels, groups = index["cls"].to_numpy(), index["group"].to_numpy()
    rows = robustness_rows(groups, per_original=int(grid.images_per_original), seed=int(cfg.seed))
    strengths = {k: [float(v) for v in levels] for k, levels in grid.perturbations.items()}
    store, jobs = input_store(cfg), int(cfg.jobs)

    start = time.perf_counter()
    cached = read_features(cache)[feature].astype(np.float64)
    features = {
        method: method_features(
            store,
            with_method(settings, method),
            feature,
            rows,
            strengths,
            # The cache holds the configured method's features of every clean image.
            clean=cached if method == settings.background.method else None,
            seed=int(cfg.seed),
            jobs=jobs,
        )
        for method in grid.candidates
    }
    described_s = time.perf_counter() - start
    result = evaluate_grid(
        features,
        labels,
        groups,
        rows,
        classifier=classifier,
        folds=int(rec.folds),
        inner_folds=int(grid.inner_folds),
        seed=int(cfg.seed),
        jobs=jobs,
    )

    def table(predicted):
        return cell_table(
            predicted,
            labels[rows],
            groups[rows],
            strengths,
            resamples=int(rec.bootstrap.resamples),
            seed=int_seed(cfg.seed, "recognition-robustness-ci"),
        )

    goal = OmegaConf.to_container(grid.goal)

    def judged(predicted):
        cells = table(predicted)
        return {**cells, "goal": goal_check(cells, **goal)}

    methods = {method: judged(result["predicted"][method]) for method in grid.candidates}
    chosen = judged(result["chosen_predicted"])
    metrics = {
        "feature": feature,
        "classifier": classifier,
        "images": int(len(rows)),
        "groups": int(len(np.unique(groups[rows]))),
        "chosen": {
            "per_fold": result["chosen"],
            "inner_scores": result["inner_scores"],
            **chosen,
        },
        "methods": methods,
    }
    write_json(reports / "robustness.json", metrics)

    def accuracies(entry):
        return {
            kind: [v["accuracy"] for v in by_strength.values()]
            for kind, by_strength in entry["cells"].items()
        }

    panels = {
        f"{method} (clean {entry['clean']['accuracy']:.3f})": accuracies(entry)
        for method, entry in methods.items()
    }
    panels[f"chosen per fold on training folds (clean {chosen['clean']['accuracy']:.3f})"] = (
        accuracies(chosen)
    )
    figure = robustness_heatmap(
        panels,
        strengths,
        reports / "figures" / "robustness.png",
        title=f"{feature} + {classifier} under perturbations of the test images "
        f"({len(rows)} images, {metrics['groups']} originals, grouped {rec.folds}-fold CV)",
    )
    for method, entry in {**methods, "chosen": chosen}.items():
        log.info(
            "%-7s clean %.3f, worst padding %s, worst middle %s, worst lighting %s / %s",
            method,
            entry["clean"]["accuracy"],
            entry["goal"]["padding_worst"],
            entry["goal"]["middle_worst"],
            entry["goal"]["lighting_middle_worst"],
            entry["goal"]["lighting_strongest_worst"],
        )
    numeric = {
        "clean": chosen["clean"]["accuracy"],
        "goal_met": float(chosen["goal"]["met"]),
        "describe_s": described_s,
    }
    return {
        "metrics": {"recognition_robustness": numeric},
        "artifacts": [reports / "robustness.json", figure],
    }

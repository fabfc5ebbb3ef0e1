"""Stage ``recognize_evaluate``: grouped 5-fold CV of 3 features x 5 classifiers (Figure 14)."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig

from rsn.io import atomic_path, write_json
from rsn.recognition.cache import read_features, read_index
from rsn.recognition.evaluation import (
    NOT_FOUND,
    confusion_matrix,
    cross_validate,
    grouped_folds,
    missing_test_classes,
    summarize,
)
from rsn.recognition.figures import confusion_figure, figure14_bars

log = logging.getLogger(__name__)

# The paper's Figure 14 headline, for the report.
PAPER_BEST = {"feature": "roi_hog", "classifier": "rbf_svm", "accuracy": 0.948}


def run(cfg: DictConfig) -> dict[str, Any]:
    """Cross-validate every (feature, classifier) pair on the cache in ``cfg.paths.recognition``.

    Writes ``{recognition_reports}/metrics.json``, ``confusion.csv`` (the best pair's
    out-of-fold predictions, for DVC's confusion template) and the figures ``figure14.png`` and
    ``confusion.png``.
    """
    rec = cfg.recognition
    cache = Path(cfg.paths.recognition)
    index = read_index(cache)
    features = read_features(cache)
    labels = index["cls"].to_numpy()
    groups = index["group"].to_numpy()
    splits = grouped_folds(labels, groups, folds=rec.folds, seed=cfg.seed)
    scores = cross_validate(
        features,
        labels,
        splits,
        classifiers=list(rec.classifiers),
        seed=cfg.seed,
        n_jobs=rec.n_jobs,
    )
    summary = summarize(scores)
    best = summary["best"]
    predicted = scores[best["feature"]][best["classifier"]]["predicted"]
    classes = list(rec.classes)
    matrix = confusion_matrix(labels, predicted, n_classes=len(classes))
    names = np.array([*classes, "not_found"])

    reports = Path(cfg.paths.recognition_reports)
    with atomic_path(reports / "confusion.csv") as tmp:
        pd.DataFrame(
            {
                "actual": names[labels],
                "predicted": names[np.where(predicted == NOT_FOUND, len(classes), predicted)],
            }
        ).to_csv(tmp, index=False)
    metrics = {
        "cv": {
            "kind": "grouped",
            "folds": int(rec.folds),
            "groups": int(len(np.unique(groups))),
            "images": int(len(labels)),
            "seed": int(cfg.seed),
        },
        **summary,
        "best": {**best, "confusion": matrix.tolist(), "confusion_columns": names.tolist()},
        "not_found": int((~index["found"].to_numpy(bool)).sum()),
        "test_folds_missing_classes": {
            str(fold): [classes[c] for c in absent]
            for fold, absent in missing_test_classes(labels, splits).items()
        },
        "paper_best": PAPER_BEST,
    }
    write_json(reports / "metrics.json", metrics)
    figures = reports / "figures"
    artifacts = [
        figure14_bars(summary, list(rec.classifiers), figures / "figure14.png"),
        confusion_figure(
            matrix,
            classes,
            f"{best['feature']} + {best['classifier']}: {best['mean']:.3f}",
            figures / "confusion.png",
        ),
        reports / "metrics.json",
        reports / "confusion.csv",
    ]
    for feature, by_classifier in summary["accuracy"].items():
        log.info(
            "%-8s %s",
            feature,
            "  ".join(f"{c} {s['mean']:.3f}±{s['std']:.3f}" for c, s in by_classifier.items()),
        )
    log.info("best: %s + %s = %.3f", best["feature"], best["classifier"], best["mean"])
    numeric = {k: metrics[k] for k in ("accuracy", "per_feature")}
    numeric["best"] = {"mean": best["mean"], "std": best["std"]}
    return {"metrics": {"recognition": numeric}, "artifacts": artifacts}

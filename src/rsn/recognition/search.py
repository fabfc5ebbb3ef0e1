"""Stage ``recognize_search``: one trial of the hyperparameter grid search, scored on a split
separate from the test folds.

"The hyper-parameters for each feature extraction method were chosen based on a grid search.
The parameters yielding the highest recognition accuracy on a separated split were chosen."
The separate split: the training part of CV fold ``search.outer_fold`` (its test fold is never
read), split again by group into a fitting part and a validation part of
``search.validation_fraction`` of the groups. One trial = the current ``recognition.hog``,
``recognition.efd`` and ``recognition.roi_hog`` values: each feature of ``search.features`` is
computed for that split and ``search.classifier`` is fitted and scored on it. A grid is a
sweep of trials (Hydra multirun or ``dvc exp run --queue``, see README).

The trial re-uses the foreground and ``R`` cached by ``recognize_features`` (they do not depend
on the swept values), so a trial costs a few seconds of features and one fit per feature.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
from omegaconf import DictConfig, OmegaConf
from sklearn.model_selection import StratifiedGroupKFold

from rsn.io import write_json
from rsn.recognition.cache import input_store, read_index, read_rois
from rsn.recognition.evaluation import fit_predict, grouped_folds
from rsn.recognition.extract import FEATURES, feature_sizes, roi_features, whole_image_hogs
from rsn.seeding import int_seed

log = logging.getLogger(__name__)


def search_split(
    labels: np.ndarray,
    groups: np.ndarray,
    *,
    folds: int,
    outer_fold: int,
    validation_fraction: float,
    seed: int,
) -> tuple[np.ndarray, np.ndarray]:
    """``(fit_rows, validation_rows)``: a grouped split of the training part of `outer_fold`.

    The rows of the outer fold's test split appear in neither part.
    """
    if not 0 < validation_fraction < 1:
        raise ValueError(f"validation_fraction={validation_fraction} must lie in (0, 1)")
    if not 0 <= outer_fold < folds:
        raise ValueError(f"outer_fold={outer_fold} is not one of the {folds} folds")
    train, _ = grouped_folds(labels, groups, folds=folds, seed=seed)[outer_fold]
    n_splits = max(2, round(1 / validation_fraction))
    inner = StratifiedGroupKFold(
        n_splits=n_splits, shuffle=True, random_state=int_seed(seed, "recognition-search")
    )
    fit, validation = next(inner.split(np.zeros(len(train)), labels[train], groups[train]))
    return train[fit], train[validation]


def trial_features(
    cfg: DictConfig, rows: np.ndarray, params: dict[str, Any], wanted: list[str]
) -> dict[str, np.ndarray]:
    """The `wanted` features of the cache's rows `rows` under `params` (NaN where not found)."""
    cache = Path(cfg.paths.recognition)
    index = read_index(cache)
    out: dict[str, np.ndarray] = {}
    if "hog" in wanted:
        out["hog"] = whole_image_hogs(input_store(cfg), rows, params, n_jobs=params["n_jobs"])
    roi_wanted = [name for name in wanted if name != "hog"]
    if roi_wanted:
        store, contours = read_rois(cache)
        position = {int(s): k for k, s in enumerate(store.index["sample"])}
        sizes = feature_sizes(params)
        not_found = {name: np.full(sizes[name], np.nan) for name in roi_wanted}
        columns: dict[str, list[np.ndarray]] = {name: [] for name in roi_wanted}
        for sample in index["sample"].to_numpy()[rows]:
            k = position.get(int(sample))
            values = (
                not_found if k is None else roi_features(store.get(k, "roi"), contours[k], params)
            )
            for name in roi_wanted:
                columns[name].append(values[name])
        out.update({name: np.stack(values) for name, values in columns.items()})
    return out


def run(cfg: DictConfig) -> dict[str, Any]:
    """Score the current feature hyperparameters on the search split; write ``search.json``."""
    params = OmegaConf.to_container(cfg.recognition, resolve=True)
    search = params["search"]
    wanted = list(search["features"])
    unknown = set(wanted) - set(FEATURES)
    if unknown:
        raise ValueError(f"recognition.search.features: unknown {sorted(unknown)}")
    index = read_index(Path(cfg.paths.recognition))
    labels = index["cls"].to_numpy()
    groups = index["group"].to_numpy()
    fit, validation = search_split(
        labels,
        groups,
        folds=params["folds"],
        outer_fold=search["outer_fold"],
        validation_fraction=search["validation_fraction"],
        seed=cfg.seed,
    )
    rows = np.concatenate([fit, validation])
    features = trial_features(cfg, rows, params, wanted)
    local_fit = np.arange(len(fit))
    local_validation = np.arange(len(fit), len(rows))
    accuracy = {}
    for name in wanted:
        predicted = fit_predict(
            search["classifier"],
            features[name],
            labels[rows],
            local_fit,
            local_validation,
            random_state=int_seed(cfg.seed, "recognition-search", search["classifier"]),
        )
        accuracy[name] = float(np.mean(predicted == labels[validation]))
        log.info("search trial %s: validation accuracy %.4f", name, accuracy[name])
    trial = {
        "hog.size_wh": params["hog"]["size_wh"],
        "efd.order": params["efd"]["order"],
        "roi_hog.size_wh": params["roi_hog"]["size_wh"],
    }
    result = {
        "split": {
            "outer_fold": search["outer_fold"],
            "fit_images": int(len(fit)),
            "validation_images": int(len(validation)),
            "fit_groups": int(len(np.unique(groups[fit]))),
            "validation_groups": int(len(np.unique(groups[validation]))),
        },
        "classifier": search["classifier"],
        "trial": trial,
        "validation_accuracy": accuracy,
    }
    path = Path(cfg.paths.recognition_reports) / "search.json"
    write_json(path, result)
    return {"metrics": {"search": {"validation_accuracy": accuracy}}, "artifacts": [path]}

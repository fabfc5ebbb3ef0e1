"""The baseline study that stages ``segment_grabcut`` and ``segment_snake`` each run for one method.

Reads the segmentation set; segments the compared frames with every candidate at every operating
point (:mod:`rsn.segmentation.baseline_frames`, cached per frame in
``paths.segmentation_cache/<method>``); chooses each outer fold's candidate on its training frames
(:mod:`rsn.segmentation.baseline_selection`), for both splits.

Outputs in ``paths.segmentation_<method>``: ``counts.csv`` (every frame, candidate and point),
``selection.csv`` (``split, fold, candidate, training_max_f1``) and ``examples.npz`` (the example
frames' masks, in their rows' order); and ``paths.segmentation_reports/<method>.json``: frames,
candidates and how many folds chose each (no wall time: timings go to MLflow only).
"""

from __future__ import annotations

import logging
import time
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf

from rsn.imagestore import ImageStore
from rsn.io import atomic_path, write_json
from rsn.segmentation.baseline_frames import baseline_frame_counts
from rsn.segmentation.baseline_selection import select_candidates
from rsn.segmentation.folds import SPLITS, example_samples, frame_assignments

log = logging.getLogger(__name__)


def run_baseline(cfg: DictConfig, method: str) -> dict[str, Any]:
    """Stage ``segment_<method>`` (see the module docstring)."""
    start = time.perf_counter()
    settings = OmegaConf.to_container(cfg.segmentation, resolve=True)
    store = ImageStore(cfg.paths.segmentation_set)
    assignments = frame_assignments(store.index, cfg)
    subset = np.flatnonzero(assignments["baseline"].to_numpy())
    examples = set(example_samples(subset, int(settings["baselines"]["examples"])).tolist())
    counts, masks = baseline_frame_counts(
        store,
        subset,
        method,
        settings,
        seed=int(cfg.seed),
        examples=examples,
        cache=Path(cfg.paths.segmentation_cache) / method,
        jobs=int(cfg.jobs),
    )
    selection = pd.concat(
        [
            select_candidates(counts, assignments[f"fold_{split}"], int(settings["folds"])).assign(
                split=split
            )
            for split in SPLITS
        ]
    )[["split", "fold", "candidate", "training_max_f1"]]
    with atomic_path(Path(cfg.paths[f"segmentation_{method}"]), directory=True) as tmp:
        counts.to_csv(tmp / "counts.csv", index=False)
        selection.to_csv(tmp / "selection.csv", index=False, float_format="%.6f")
        with open(tmp / "examples.npz", "wb") as handle:
            np.savez_compressed(
                handle, **{str(s): np.packbits(m, axis=-1) for s, m in masks.items()}
            )
    chosen = {
        split: selection[selection["split"] == split]["candidate"].value_counts().to_dict()
        for split in SPLITS
    }
    metrics = {
        "frames": int(len(subset)),
        "candidates": list(dict.fromkeys(counts["candidate"])),
        "folds_choosing": {s: {k: int(v) for k, v in c.items()} for s, c in chosen.items()},
    }
    report = Path(cfg.paths.segmentation_reports) / f"{method}.json"
    write_json(report, metrics)
    log.info("%s: %d frames, candidates chosen %s", method, len(subset), chosen)
    return {
        "metrics": {"frames": metrics["frames"], "time_s": time.perf_counter() - start},
        "artifacts": [report],
    }

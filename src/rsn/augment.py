"""Stages ``augment_segmentation`` and ``augment_recognition``: the augmented data sets.

Both write :mod:`rsn.imagestore` folders that later stages memory-map; each is its own DVC
stage so that changing one recipe does not recompute the other.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import pandas as pd
from joblib import Parallel, delayed
from omegaconf import DictConfig
from tqdm import tqdm

from rsn.augment_segmentation import ORIGINALS, compare_with_published, read_original, rotate
from rsn.imagestore import write_store
from rsn.io import write_json

log = logging.getLogger(__name__)


def _rotations_of(raw: Path, original: int, angles: list[float], compare: bool):
    fields = read_original(raw, original)
    rotated = [rotate(fields, angle) for angle in angles]
    closeness = []
    if compare:
        for angle, sample in zip(angles, rotated, strict=True):
            # The authors published only the 8 multiples of 45 degrees.
            if angle % 45 == 0 and 0 <= angle < 360:
                closeness.append(
                    {"original": original, "angle": angle}
                    | compare_with_published(raw, original, int(angle) // 45, sample)
                )
    return rotated, closeness


def run_segmentation(cfg: DictConfig) -> dict[str, Any]:
    """Write the rotated segmentation set and measure it against the authors' rotations."""
    settings = cfg.augment.segmentation
    raw = Path(cfg.paths.raw)
    originals = list(settings.originals) if settings.originals is not None else list(ORIGINALS)
    angles = [float(angle) for angle in settings.angles]
    unknown = sorted(set(originals) - set(ORIGINALS))
    if unknown:
        raise ValueError(f"augment.segmentation.originals: {unknown} not in 1..60")

    jobs = Parallel(n_jobs=int(settings.n_jobs), return_as="generator")(
        delayed(_rotations_of)(raw, original, angles, bool(settings.compare_with_published))
        for original in originals
    )
    closeness: list[dict[str, float]] = []

    def samples():
        number = 0
        progress = tqdm(zip(originals, jobs, strict=True), total=len(originals), desc="rotate")
        for original, (rotated, measured) in progress:
            closeness.extend(measured)
            for angle, fields in zip(angles, rotated, strict=True):
                yield {"sample": number, "original": original, "angle": angle}, fields
                number += 1

    store = write_store(cfg.paths.segmentation_set, samples())
    metrics: dict[str, Any] = {"samples": len(store), "originals": len(originals)}
    if closeness:
        table = pd.DataFrame(closeness)
        metrics["vs_published"] = {
            column: {"mean": float(table[column].mean()), "min": float(table[column].min())}
            for column in ("color_psnr_db", "label_mean_iou", "mayo_iou")
        }
    reports = Path(cfg.paths.augment_reports)
    write_json(reports / "segmentation.json", metrics)
    log.info("segmentation set: %d samples from %d originals", len(store), len(originals))
    return {"metrics": metrics, "artifacts": [reports / "segmentation.json"]}


def run_recognition(cfg: DictConfig) -> dict[str, Any]:
    """Write the published and the regenerated recognition sets and compare them."""
    from rsn.augment_recognition import build_recognition_sets

    reports = Path(cfg.paths.augment_reports) / "recognition"
    metrics = build_recognition_sets(
        Path(cfg.paths.raw),
        cfg.augment.recognition,
        seed=int(cfg.seed),
        published_out=Path(cfg.paths.recognition_published),
        regenerated_out=Path(cfg.paths.recognition_regenerated),
        report_dir=reports,
    )
    write_json(Path(cfg.paths.augment_reports) / "recognition.json", metrics)
    return {
        "metrics": metrics,
        "artifacts": [reports, Path(cfg.paths.augment_reports) / "recognition.json"],
    }

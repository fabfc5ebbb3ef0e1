"""Synthetic force traces with known outcomes, for the analysis tests (no simulator needed)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from rsn.grasp.analysis.traces import write_trace


def trace(
    protocol: str,
    instrument: str,
    n_picked: int,
    *,
    trial: str | None = None,
    pose: str = "flat",
    **per_trial,
) -> pd.DataFrame:
    """A valid four-sample trace of one trial; `per_trial` adds the rig's per-trial columns
    (``study``, ``scene``, ``batch``, ``added_angle_deg``, ``misalignment_deg``, ``failure``)."""
    rows = 4
    frame = pd.DataFrame(
        {
            "trial": trial or f"{protocol}_{instrument}",
            "protocol": protocol,
            "instrument": instrument,
            "pose": pose,
            "time_s": [0.2 * (k + 1) for k in range(rows)],
            "phase": ["move", "contact", "grasp", "lift"],
            **{f"raw_{side}": 1.0 for side in ("up", "down", "left", "right")},
            "f_up": [0.0, 0.9, 0.2, 0.0],
            "f_down": [0.0, 0.8, 0.2, 0.0],
            "f_left": [0.0, 0.7, 0.2, 0.0],
            "f_right": [0.0, 0.9, 0.2, 0.0],
            "theta_deg": [0.0, 4.0, 1.0, 0.0],
            "n_picked": n_picked,
        }
    )
    for column, value in per_trial.items():
        frame[column] = value
    return frame


def study_trace(
    study: str,
    protocol: str,
    instrument: str,
    scene: int,
    n_picked: int,
    *,
    batch: int = 0,
    added_angle_deg: float = 0.0,
    misalignment_deg: float = 2.0,
    failure: str | None = None,
    pose: str = "flat",
) -> tuple[str, pd.DataFrame]:
    """The rig's file stem and trace for one trial of a study (the interface's naming)."""
    stem = f"{study}_{protocol}_{instrument}_{scene:03d}"
    if study == "sensitivity":
        stem += f"_a{added_angle_deg:g}"
    cause = ("" if n_picked else "weak_hold") if failure is None else failure
    frame = trace(
        protocol,
        instrument,
        n_picked,
        trial=stem,
        pose=pose,
        study=study,
        scene=scene,
        batch=batch,
        added_angle_deg=added_angle_deg,
        misalignment_deg=misalignment_deg,
        failure=cause,
    )
    return stem, frame


def write_study(folder: Path, outcomes: dict[tuple, int], **options) -> list[Path]:
    """Write one trace per ``(study, protocol, instrument, scene) -> n_picked`` into `folder`."""
    folder.mkdir(parents=True, exist_ok=True)
    paths = []
    for (study, protocol, instrument, scene), picked in outcomes.items():
        stem, frame = study_trace(study, protocol, instrument, scene, picked, **options)
        path = folder / f"{stem}.csv"
        write_trace(path, frame)
        paths.append(path)
    return paths


def sensing_bench(offset: float = 1.0) -> pd.DataFrame:
    """A sensing bench (two surfaces, tilts 0-30 deg in 8 azimuths) whose estimate is the true
    tilt + `offset` up to 20 deg and saturates at 20 deg beyond."""
    tilts = np.arange(0, 31, 5.0)
    azimuths = np.arange(0, 360, 45.0)
    rows = [
        {"surface": surface, "true_tilt_deg": t, "azimuth_deg": a, "estimated_tilt_deg": t + offset}
        for surface in ("plate", "scalpel")
        for t in tilts
        for a in azimuths
    ]
    frame = pd.DataFrame(rows)
    # Beyond 20 deg the estimate saturates: it must not enter the headline.
    frame.loc[frame["true_tilt_deg"] > 20, "estimated_tilt_deg"] = 20.0
    return frame

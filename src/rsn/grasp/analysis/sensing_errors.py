"""How well the force sensors measure tilt: the sensing bench's errors.

The rig's sensing bench presses the end effector onto surfaces at known tilts and azimuths
and writes one row per probe (``paths.grasp_sensing_bench``, CSV): ``surface`` (a steel plate
or an instrument), ``true_tilt_deg``, ``azimuth_deg``, ``estimated_tilt_deg`` (the tilt the
force loop reads from eq. 6's forces) and optionally ``aligned_deg`` (the face's angle to the
surface once the loop has turned it). The paper's premise ("Reactive Grasping Protocol") is
that the forces give the contact orientation; the goal set for the rig is a median error of at
most 2° and a correlation of at least 0.95 over tilts up to 20° (the range where the reactive
loop acts), so the headline numbers are taken over those probes.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

COLUMNS = ("surface", "true_tilt_deg", "azimuth_deg", "estimated_tilt_deg")
_NUMERIC = COLUMNS[1:]


def read_sensing_bench(path: str | os.PathLike) -> pd.DataFrame:
    """The bench's probes, validated.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`COLUMNS` (numeric ones as float), one row per probe.

    Raises
    ------
    ValueError
        Naming `path`: missing or unreadable, a missing column, no rows, a non-numeric or
        non-finite value, or a negative tilt.
    """
    path = Path(path)
    try:
        bench = pd.read_csv(path)
    except FileNotFoundError:
        raise ValueError(f"{path}: sensing bench missing (run stage grasp_sensing_bench)") from None
    except (pd.errors.EmptyDataError, pd.errors.ParserError) as error:
        raise ValueError(f"{path}: not a readable sensing-bench CSV ({error})") from None
    missing = [c for c in COLUMNS if c not in bench.columns]
    if missing:
        raise ValueError(f"{path}: sensing bench lacks column(s) {missing}; needs {list(COLUMNS)}")
    if bench.empty:
        raise ValueError(f"{path}: sensing bench has no probes")
    for column in _NUMERIC:
        values = pd.to_numeric(bench[column], errors="coerce")
        if not np.isfinite(values.to_numpy(float)).all():
            raise ValueError(f"{path}: column {column!r} has missing or non-finite values")
        bench[column] = values.astype(float)
    if (bench[["true_tilt_deg", "estimated_tilt_deg"]] < 0).any(axis=None):
        raise ValueError(f"{path}: tilts must be >= 0 degrees")
    bench["surface"] = bench["surface"].astype(str)
    return bench


def sensing_errors(bench: pd.DataFrame, *, max_tilt_deg: float = 20.0) -> tuple[dict, dict]:
    """Tilt error and correlation over the probes up to `max_tilt_deg`, and per surface.

    Parameters
    ----------
    bench : pandas.DataFrame
        :func:`read_sensing_bench` output.
    max_tilt_deg : float, keyword-only
        Probes with ``true_tilt_deg <= max_tilt_deg`` make the headline.

    Returns
    -------
    headline : dict
        ``probes, max_tilt_deg, tilt_error_median_deg, tilt_error_p90_deg, tilt_correlation``
        (Pearson r of estimated against true tilt; None when either has no spread), and
        ``tilt_error_median_deg_all`` over every probe; ``aligned_median_deg`` (the face's
        final angle to the surface after the servo) when the bench has an ``aligned_deg``
        column.
    detail : dict
        ``{surface: {probes, tilt_error_median_deg, tilt_error_p90_deg, tilt_correlation}}``
        over the headline's probes.
    """
    within = bench[bench["true_tilt_deg"] <= max_tilt_deg]
    headline = {
        "max_tilt_deg": float(max_tilt_deg),
        **_errors(within),
        "tilt_error_median_deg_all": float(np.median(_error(bench))),
    }
    if "aligned_deg" in bench:
        headline["aligned_median_deg"] = float(np.median(within["aligned_deg"]))
    detail = {surface: _errors(group) for surface, group in within.groupby("surface", sort=True)}
    return headline, detail


def _error(probes: pd.DataFrame) -> np.ndarray:
    return np.abs(probes["estimated_tilt_deg"] - probes["true_tilt_deg"]).to_numpy(float)


def _errors(probes: pd.DataFrame) -> dict:
    if probes.empty:
        return {
            "probes": 0,
            "tilt_error_median_deg": None,
            "tilt_error_p90_deg": None,
            "tilt_correlation": None,
        }
    error = _error(probes)
    true, estimated = (probes[c].to_numpy(float) for c in ("true_tilt_deg", "estimated_tilt_deg"))
    spread = np.ptp(true) > 0 and np.ptp(estimated) > 0
    return {
        "probes": len(probes),
        "tilt_error_median_deg": float(np.median(error)),
        "tilt_error_p90_deg": float(np.percentile(error, 90)),
        "tilt_correlation": float(np.corrcoef(true, estimated)[0, 1]) if spread else None,
    }

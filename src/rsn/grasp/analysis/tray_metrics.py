"""The tray study's metrics per protocol, from the attempt log, with bootstrap intervals over trays.

Per protocol, over its trays (``n`` trays of ``N`` instruments each):

* ``cleared_fraction``: instruments cleared / ``N``, the mean over trays;
* ``attempts_per_instrument``: attempts / instruments cleared, pooled (sum over trays of the
  attempts over the sum of the cleared);
* ``double_pick_rate``: attempts that cleared two or more / attempts that cleared any, pooled;
* ``dropped_off_tray``: instruments that left the tray other than onto the pad, per tray;
* ``failure_rates``: per cause, failed attempts of that cause / attempts, pooled;
* ``attempts_per_tray``, ``time_per_tray_s`` (simulated seconds) and ``trays_cleared`` (the
  share of trays emptied within the budget).

Every value carries a ``{low, high}`` percentile-bootstrap interval over trays (the tray is
the resampling unit: attempts on one tray share its layout and history, so they are not
independent; a pooled rate is recomputed on each resample of trays,
:func:`rsn.stats.bootstrap_indices`). The resampling is seeded
(``rng(seed, "grasp", "tray", "bootstrap", protocol)``). A rate without a denominator (the
double-pick rate where nothing was cleared) is null, and its interval is taken over the
resamples where it is defined.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from rsn.seeding import rng
from rsn.stats import bootstrap_indices, percentile_interval, ratio

CAUSES = ("no_plan", "no_contact", "weak_hold", "knocked_off", "lost_in_lift", "lost_in_transfer")
COLUMNS = ("tray", "protocol", "attempt", "picked", "dropped_off_tray", "failure", "duration_s")


def tray_metrics(
    attempts: pd.DataFrame,
    *,
    instruments: int,
    resamples: int,
    confidence: float,
    seed: int,
) -> dict[str, dict[str, Any]]:
    """The metrics (module doc) of each protocol in the attempt log `attempts`.

    Parameters
    ----------
    attempts : pandas.DataFrame
        One row per attempt with at least :data:`COLUMNS` (``failure`` empty when it cleared).
    instruments : int, keyword-only
        Instruments per tray (31).
    resamples : int, keyword-only
        Bootstrap resamples of the trays.
    confidence : float, keyword-only
        Two-sided coverage of the intervals, in (0, 1).
    seed : int, keyword-only

    Returns
    -------
    dict
        ``{protocol: {metric: value, metric + "_ci": {"low", "high"}, ...}}``.
    """
    missing = sorted(set(COLUMNS) - set(attempts.columns))
    if missing:
        raise ValueError(f"tray attempt log: missing columns {missing}")
    if not 0 < confidence < 1:
        raise ValueError(f"confidence = {confidence}: must lie in (0, 1)")
    if resamples < 1 or instruments < 1:
        raise ValueError(f"need resamples >= 1 and instruments >= 1: {resamples}, {instruments}")
    unknown = sorted(set(attempts["failure"].fillna("")) - {"", *CAUSES})
    if unknown:
        raise ValueError(f"tray attempt log: unknown failure causes {unknown}; known {CAUSES}")
    out = {}
    for protocol, log in attempts.groupby("protocol", sort=False):
        totals = {k: v.to_numpy() for k, v in _per_tray(log, instruments).items()}
        trays = len(totals["attempts"])
        stream = rng(seed, "grasp", "tray", "bootstrap", str(protocol))
        draws = bootstrap_indices(trays, resamples=resamples, rng=stream)
        metrics: dict[str, Any] = {"trays": trays}
        values = _values(totals, instruments)
        boot = [_values({k: v[d] for k, v in totals.items()}, instruments) for d in draws]
        for key, value in values.items():
            samples = np.array([b[key] for b in boot], dtype=float)  # an undefined rate: NaN
            metrics[key] = _clean(value)
            metrics[f"{key}_ci"] = _defined_interval(samples, confidence=confidence)
        out[str(protocol)] = metrics
    return out


def _per_tray(log: pd.DataFrame, instruments: int) -> pd.DataFrame:
    failure = log["failure"].fillna("")
    frame = pd.DataFrame(
        {
            "tray": log["tray"],
            "attempts": 1,
            "cleared": log["picked"],
            "successes": (log["picked"] > 0).astype(int),
            "doubles": (log["picked"] > 1).astype(int),
            "dropped": log["dropped_off_tray"],
            "time": log["duration_s"],
            **{cause: (failure == cause).astype(int) for cause in CAUSES},
        }
    )
    totals = frame.groupby("tray").sum()
    if (totals["cleared"] + totals["dropped"] > instruments).any():
        raise ValueError(f"tray attempt log: a tray clears or drops more than {instruments}")
    return totals


def _values(totals: dict[str, np.ndarray], instruments: int) -> dict[str, float | None]:
    attempts = totals["attempts"].sum()
    values = {
        "cleared_fraction": float((totals["cleared"] / instruments).mean()),
        "attempts_per_instrument": ratio(attempts, totals["cleared"].sum()),
        "double_pick_rate": ratio(totals["doubles"].sum(), totals["successes"].sum()),
        "dropped_off_tray": float(totals["dropped"].mean()),
        "trays_cleared": float((totals["cleared"] == instruments).mean()),
        "attempts_per_tray": float(totals["attempts"].mean()),
        "time_per_tray_s": float(totals["time"].mean()),
    }
    for cause in CAUSES:
        values[f"failure_rate_{cause}"] = ratio(totals[cause].sum(), attempts)
    return values


def _defined_interval(samples: np.ndarray, *, confidence: float) -> dict[str, float | None]:
    # A pooled rate is NaN on the resamples that drew no tray with its denominator: those are
    # left out, and without any resample where it is defined the interval is null.
    if not np.isfinite(samples).any():
        return {"low": None, "high": None}
    low, high = percentile_interval(samples[~np.isnan(samples)], confidence=confidence)
    return {"low": _clean(low), "high": _clean(high)}


def _clean(value: float | None) -> float | None:
    # JSON has no NaN: an undefined rate (no denominator) is null.
    return None if value is None or not np.isfinite(value) else round(float(value), 6)

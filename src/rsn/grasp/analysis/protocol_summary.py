"""One protocol's numbers over a set of trials: rates with intervals, misalignment, failures.

The paper's definitions ("Reactive Grasping Experiment"): a pick succeeds when at least one
instrument reaches the pad; a false alarm lifts more than one, and the paper's false-alarm rate
divides by the successful picks ("6 out of the 46 successful picks ... 13 %"): that is
``false_alarm_rate`` (interval ``false_alarm_ci``); ``false_alarms_per_trial`` divides by every
trial. Every rate (:func:`rsn.stats.ratio`: None without a denominator) carries a Wilson
interval (:func:`wilson_ci`) as ``{"low", "high"}``, or None when it has no trials.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from rsn.grasp.analysis.outcomes import FAILURES, UNRECORDED
from rsn.stats import low_high, mean_interval, ratio, wilson_interval


def protocol_summary(rows: pd.DataFrame, *, confidence: float = 0.95) -> dict:
    """Rates, intervals, misalignment and failure causes of one protocol's trials.

    Parameters
    ----------
    rows : pandas.DataFrame
        Trials of one protocol (:func:`rsn.grasp.analysis.outcomes.trial_outcomes` rows).
    confidence : float, keyword-only
        Coverage of every interval.

    Returns
    -------
    dict
        ``trials, successes, false_alarms, success_rate, success_ci, false_alarm_rate,
        false_alarm_ci, false_alarms_per_trial, false_alarms_per_trial_ci, misalignment_deg,
        failures, time_per_pick_s`` (simulated seconds from the trace's start to its last
        sample: mean and t interval) and ``per_instrument`` (``{type: rates without
        intervals}``).
    """
    return {
        **rates(rows, confidence=confidence),
        "time_per_pick_s": mean_interval(rows["duration_s"], confidence=confidence),
        "misalignment_deg": misalignment(rows),
        "failures": failure_counts(rows),
        # Per type, the counts and rates only: their intervals are in per_instrument.csv
        # (Figure 13's data), which keeps the headline file small.
        "per_instrument": {
            instrument: {
                key: value
                for key, value in rates(group, confidence=confidence).items()
                if not key.endswith("_ci")
            }
            for instrument, group in rows.groupby("instrument", sort=True)
        },
    }


def rates(rows: pd.DataFrame, *, confidence: float = 0.95) -> dict:
    """Success and false-alarm counts and rates of `rows`, each rate with its interval."""
    trials, successes = len(rows), int(rows["success"].sum())
    false_alarms = int(rows["false_alarm"].sum())
    return {
        "trials": trials,
        "successes": successes,
        "false_alarms": false_alarms,
        "success_rate": ratio(successes, trials),
        "success_ci": wilson_ci(successes, trials, confidence=confidence),
        "false_alarm_rate": ratio(false_alarms, successes) if successes else 0.0,
        "false_alarm_ci": wilson_ci(false_alarms, successes, confidence=confidence),
        "false_alarms_per_trial": ratio(false_alarms, trials),
        "false_alarms_per_trial_ci": wilson_ci(false_alarms, trials, confidence=confidence),
    }


def wilson_ci(successes: int, trials: int, *, confidence: float = 0.95) -> dict | None:
    """The Wilson interval of ``successes / trials`` as ``{"low", "high"}``; None if no trials."""
    return low_high(wilson_interval(successes, trials, confidence=confidence))


def per_instrument_table(rows: pd.DataFrame, *, confidence: float = 0.95) -> pd.DataFrame:
    """Figure 13's data: one row per study, instrument type and protocol.

    Returns
    -------
    pandas.DataFrame
        Columns ``study, instrument, protocol, trials, successes, false_alarms, success_rate,
        success_low, success_high, false_alarm_rate, false_alarms_per_trial``.
    """
    records = []
    for (study, instrument, protocol), group in rows.groupby(
        ["study", "instrument", "protocol"], sort=True
    ):
        block = rates(group, confidence=confidence)
        ci = block["success_ci"] or {"low": None, "high": None}
        records.append(
            {
                "study": study,
                "instrument": instrument,
                "protocol": protocol,
                **{k: block[k] for k in ("trials", "successes", "false_alarms", "success_rate")},
                "success_low": ci["low"],
                "success_high": ci["high"],
                "false_alarm_rate": block["false_alarm_rate"],
                "false_alarms_per_trial": block["false_alarms_per_trial"],
            }
        )
    return pd.DataFrame.from_records(records)


def misalignment(rows: pd.DataFrame) -> dict:
    """Median and 90th percentile of the switch-on misalignment, overall and per pose class.

    Trials where the magnet never switched on (misalignment not recorded) are left out; ``n``
    counts the trials measured.
    """
    return {
        **_quantiles(rows["misalignment_deg"]),
        "per_pose": {
            pose: _quantiles(group["misalignment_deg"])
            for pose, group in rows.groupby("pose_class", sort=True)
        },
    }


def failure_counts(rows: pd.DataFrame) -> dict[str, int]:
    """``{cause: count}`` over the failed trials: every cause of the rig, and ``unrecorded``
    when a log gave none."""
    causes = rows.loc[~rows["success"], "failure"].value_counts()
    counts = {cause: int(causes.get(cause, 0)) for cause in FAILURES}
    if UNRECORDED in causes:
        counts[UNRECORDED] = int(causes[UNRECORDED])
    return counts


def _quantiles(values: pd.Series) -> dict:
    measured = values.to_numpy(float)
    measured = measured[np.isfinite(measured)]
    if not len(measured):
        return {"median": None, "p90": None, "n": 0}
    return {
        "median": float(np.median(measured)),
        "p90": float(np.percentile(measured, 90)),
        "n": len(measured),
    }

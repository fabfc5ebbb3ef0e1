"""The grasping experiment's numbers, computed from force traces alone.

* success: at least one instrument on the recognition pad (``n_picked >= 1``);
* false alarm: more than one (``n_picked > 1``). The paper's rate divides by the successful
  picks ("6 out of the 46 successful picks ... 13 %"), and so does ``false_alarm_rate``;
  ``false_alarms_per_trial`` divides by all trials;
* the paired one-tailed t-test (RG > OLG) over the per-instrument success rates
  (``scipy.stats.ttest_rel(..., alternative="greater")``, paper: p = 0.029);
* contact peaks of a trace (Figure 8): peaks of the summed normalised forces.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import signal, stats

from rsn.grasp.traces import NORMALISED


def summarise(traces: list[pd.DataFrame]) -> pd.DataFrame:
    """One row per trial: trial, protocol, instrument, pose, n_picked, success, false_alarm.

    Raises
    ------
    ValueError
        Two traces with the same trial id.
    """
    rows = [
        {
            "trial": str(trace["trial"].iloc[0]),
            "protocol": str(trace["protocol"].iloc[0]),
            "instrument": str(trace["instrument"].iloc[0]),
            "pose": str(trace["pose"].iloc[0]),
            "n_picked": int(trace["n_picked"].iloc[0]),
        }
        for trace in traces
    ]
    table = pd.DataFrame(rows, columns=["trial", "protocol", "instrument", "pose", "n_picked"])
    duplicated = table["trial"][table["trial"].duplicated()]
    if len(duplicated):
        raise ValueError(
            f"traces: trial id(s) {sorted(set(duplicated))} appear in more than one file"
        )
    table["success"] = table["n_picked"] >= 1
    table["false_alarm"] = table["n_picked"] > 1
    return table


def _rates(rows: pd.DataFrame) -> dict[str, float | int | None]:
    successes = int(rows["success"].sum())
    false_alarms = int(rows["false_alarm"].sum())
    return {
        "trials": len(rows),
        "successes": successes,
        "false_alarms": false_alarms,
        "success_rate": successes / len(rows),
        "false_alarm_rate": false_alarms / successes if successes else 0.0,
        "false_alarms_per_trial": false_alarms / len(rows),
    }


def protocol_rates(summary: pd.DataFrame) -> dict[str, dict]:
    """``{protocol: {success_rate, false_alarm_rate, ..., per_instrument: {type: {...}}}}``."""
    result = {}
    for protocol, rows in summary.groupby("protocol", sort=True):
        result[protocol] = {
            **_rates(rows),
            "per_instrument": {
                instrument: _rates(group)
                for instrument, group in rows.groupby("instrument", sort=True)
            },
        }
    return result


def paired_t_test(rates: dict[str, dict]) -> float | None:
    """One-tailed p of ``RG > OLG`` over the instruments both protocols have; None if undefined.

    Undefined when a protocol is missing, fewer than two instruments are shared, or the
    per-instrument differences are all equal (zero variance).
    """
    if not {"rg", "olg"} <= rates.keys():
        return None
    shared = sorted(rates["rg"]["per_instrument"].keys() & rates["olg"]["per_instrument"].keys())
    if len(shared) < 2:
        return None
    rg = np.array([rates["rg"]["per_instrument"][k]["success_rate"] for k in shared])
    olg = np.array([rates["olg"]["per_instrument"][k]["success_rate"] for k in shared])
    if np.ptp(rg - olg) == 0:
        return None
    p = float(stats.ttest_rel(rg, olg, alternative="greater").pvalue)
    return p if math.isfinite(p) else None


def contact_peaks(
    trace: pd.DataFrame, *, height: float = 0.5, prominence: float = 0.3
) -> np.ndarray:
    """Row positions of the contact peaks in a trace: peaks of the summed normalised forces.

    Parameters
    ----------
    trace : pandas.DataFrame
        A validated trace.
    height, prominence : float, keyword-only
        ``scipy.signal.find_peaks`` limits on the summed forces (0..4).

    Returns
    -------
    (K,) int64
    """
    total = trace[list(NORMALISED)].to_numpy().sum(axis=1)
    peaks, _ = signal.find_peaks(
        np.concatenate([[0.0], total, [0.0]]), height=height, prominence=prominence
    )
    return peaks - 1

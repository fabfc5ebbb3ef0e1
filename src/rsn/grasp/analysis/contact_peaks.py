"""Figure 8's data: the contact peaks of a force trace and the trial that shows them best."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy import signal

from rsn.grasp.analysis.traces import NORMALISED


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


def figure8_trace(traces: Sequence[pd.DataFrame]) -> pd.DataFrame:
    """The trace Figure 8 draws, from the paper's study when there is one.

    A successful single-pick RG trial with as close to three contact peaks as there is (the
    paper's Figure 8: first contact, a contact after correcting, the final stable one); ties
    go to the last trial id.
    """
    candidates = [t for t in traces if t["protocol"].iloc[0] == "rg"] or list(traces)
    candidates = [t for t in candidates if _study(t) == "paper"] or candidates
    return max(
        candidates,
        key=lambda t: (
            int(t["n_picked"].iloc[0]) == 1,
            -abs(len(contact_peaks(t)) - 3),
            str(t["trial"].iloc[0]),
        ),
    )


def _study(trace: pd.DataFrame) -> str:
    return str(trace["study"].iloc[0]) if "study" in trace else "paper"

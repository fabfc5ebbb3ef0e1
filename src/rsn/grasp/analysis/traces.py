"""The force-trace file format: what the rig writes and a real robot's logs can replace.

One CSV file per trial (UTF-8, header row, comma-separated, ``.`` decimals), one row per 5 Hz
sensor sample, rows in time order. Columns (all required; extra columns are kept, unused):

============== ======= ===============================================================
column         type    meaning
============== ======= ===============================================================
trial          str     trial id, the same on every row (the file stem)
protocol       str     ``rg`` (reactive), ``olg`` (open loop) or ``arg`` (adaptive)
instrument     str     target type: retractor, scalpel, babcock, scissors, hemostat
pose           str     pose estimate's call: ``flat`` or ``standing``
time_s         float   seconds since the trial's start, strictly increasing
phase          str     settle, move, approach, contact, correct, grasp, lift, shed, transfer,
                       release
raw_up ...     float   raw sensor readings ``raw_up, raw_down, raw_left, raw_right`` (sensor units)
f_up ...       float   eq. 6 normalised readings ``f_up, f_down, f_left, f_right``, in [0, 1]
theta_deg      float   angle between the force-plane normal and the wrist's z axis, degrees
n_picked       int     instruments on the recognition pad at the end (same on every row)
============== ======= ===============================================================

The rig adds the trial's design and outcome, the same on every row (:data:`TRIAL_COLUMNS`;
optional when reading real logs, which need not have them):

================= ===== ============================================================
column            type  meaning
================= ===== ============================================================
study             str   ``paper``, ``powered`` or ``sensitivity``
scene             int   scene id; the same id under each protocol of a study = the pair
batch             int   scene batch (the spread between batches)
added_angle_deg   float orientation error added to the approach (sensitivity study)
misalignment_deg  float angle between magnet face and target face at magnet switch-on
failure           str   ``""`` on success, else the first stage that failed: no_contact,
                        weak_hold, lost_in_lift, lost_in_transfer, knocked_off
================= ===== ============================================================

File stem: ``<study>_<protocol>_<instrument>_<scene:03d>`` (``_a<angle>`` appended in the
sensitivity study). A trial succeeds when ``n_picked >= 1`` and is a false alarm when
``n_picked > 1``.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from rsn.io import atomic_path

RAW = ("raw_up", "raw_down", "raw_left", "raw_right")
NORMALISED = ("f_up", "f_down", "f_left", "f_right")
COLUMNS = (
    "trial",
    "protocol",
    "instrument",
    "pose",
    "time_s",
    "phase",
    *RAW,
    *NORMALISED,
    "theta_deg",
    "n_picked",
)
NUMERIC = ("time_s", *RAW, *NORMALISED, "theta_deg", "n_picked")
TRIAL_COLUMNS = ("study", "scene", "batch", "added_angle_deg", "misalignment_deg", "failure")
PROTOCOLS = ("olg", "rg", "arg")


def validate(trace: pd.DataFrame, source: str | os.PathLike) -> pd.DataFrame:
    """Check `trace` against the format; return it with numeric columns as floats/ints.

    Raises
    ------
    ValueError
        Naming `source`: missing columns, an empty trace, non-numeric or NaN values, time not
        strictly increasing, normalised forces outside [0, 1], an unknown protocol, or a trial,
        protocol, instrument or ``n_picked`` that changes within the file.
    """
    missing = [c for c in COLUMNS if c not in trace.columns]
    if missing:
        raise ValueError(
            f"{source}: trace lacks column(s) {missing}; the format needs {list(COLUMNS)}"
        )
    if trace.empty:
        raise ValueError(f"{source}: trace has no rows")
    trace = trace.copy()
    for column in NUMERIC:
        values = pd.to_numeric(trace[column], errors="coerce")
        bad = values.isna()
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise ValueError(
                f"{source}: column {column!r} has {int(bad.sum())} missing or non-numeric "
                f"value(s), first at data row {row + 1}"
            )
        trace[column] = values.astype(float)
    time = trace["time_s"].to_numpy()
    steps = np.diff(time)
    if (steps <= 0).any():
        row = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise ValueError(
            f"{source}: time_s is not strictly increasing at data row {row + 1} "
            f"({time[row - 1]} then {time[row]})"
        )
    forces = trace[list(NORMALISED)].to_numpy()
    if ((forces < 0) | (forces > 1)).any():
        raise ValueError(f"{source}: normalised forces f_* must lie in [0, 1]")
    for column in ("trial", "protocol", "instrument", "n_picked"):
        if trace[column].nunique() != 1:
            raise ValueError(f"{source}: column {column!r} must be constant within a trial's trace")
    protocol = str(trace["protocol"].iloc[0])
    if protocol not in PROTOCOLS:
        raise ValueError(f"{source}: protocol {protocol!r} is not one of {PROTOCOLS}")
    picked = trace["n_picked"].iloc[0]
    if picked < 0 or picked != int(picked):
        raise ValueError(f"{source}: n_picked must be a non-negative integer, got {picked}")
    trace["n_picked"] = trace["n_picked"].astype(int)
    return trace


def read_trace(path: str | os.PathLike) -> pd.DataFrame:
    """Read and :func:`validate` one trace file."""
    path = Path(path)
    try:
        trace = pd.read_csv(path)
    except (pd.errors.EmptyDataError, pd.errors.ParserError) as error:
        raise ValueError(f"{path}: not a readable CSV trace ({error})") from None
    return validate(trace, path)


def read_traces(folder: str | os.PathLike) -> list[pd.DataFrame]:
    """Every ``*.csv`` trace in `folder` (sorted by name), validated."""
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"{folder}: no such trace folder")
    files = sorted(folder.glob("*.csv"))
    if not files:
        raise ValueError(f"{folder}: holds no *.csv trace files")
    return [read_trace(path) for path in files]


def write_trace(path: str | os.PathLike, trace: pd.DataFrame) -> None:
    """Validate `trace` and write it atomically as CSV (format order, then the extras)."""
    trace = validate(trace, path)
    ordered = [*COLUMNS, *[c for c in trace.columns if c not in COLUMNS]]
    with atomic_path(path) as tmp:
        trace[ordered].to_csv(tmp, index=False, float_format="%.6g")

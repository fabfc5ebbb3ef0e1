"""One row per trial, from the force traces: what happened and to which scene.

Each trace (:mod:`rsn.grasp.analysis.traces`) gives its trial's ``trial, protocol, instrument, pose,
n_picked``; the rig adds per-trial columns, the same value on every row of a file:

================== ======= ===========================================================
column             type    meaning (default when a real robot's log lacks the column)
================== ======= ===========================================================
study              str     ``paper`` (10 picks per type), ``powered`` or ``sensitivity``
                           (default ``paper``)
scene              int     the scene id; the same id under both protocols within a study
                           (and instrument and added angle) is one pair (default: the
                           trial's index within its protocol and instrument, by file name)
batch              int     the scene batch, for the spread between batches (default 0)
added_angle_deg    float   orientation error added to the pose estimate (default 0)
misalignment_deg   float   face-to-surface angle when the magnet switched on; empty when
                           it never did (default: not measured)
failure            str     ``""`` on success, else one of :data:`FAILURES` (default
                           ``unrecorded`` for a failed trial)
true_pose          str     optional: the pile's true pose class; else ``pose`` (the
                           estimate's call) is the pose class
================== ======= ===========================================================

The rig writes the true pose class to its trial table (``paths.grasp_trials``) rather than to
the traces: :func:`with_true_pose` takes it from there.

A trial succeeds when ``n_picked >= 1`` and is a false alarm when ``n_picked > 1``.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
import pandas as pd

STUDIES = ("paper", "powered", "sensitivity")
FAILURES = ("no_contact", "weak_hold", "lost_in_lift", "lost_in_transfer", "knocked_off")
UNRECORDED = "unrecorded"
PAIR_KEY = ("study", "instrument", "added_angle_deg", "scene")
_INTEGER = ("scene", "batch")


def trial_outcomes(
    traces: Sequence[pd.DataFrame], sources: Sequence[str | os.PathLike]
) -> pd.DataFrame:
    """One row per trial: its identity, scene, outcome and misalignment.

    Parameters
    ----------
    traces : sequence of pandas.DataFrame
        Validated traces (:func:`rsn.grasp.analysis.traces.read_traces`).
    sources : sequence of path-like
        The file of each trace, named in errors.

    Returns
    -------
    pandas.DataFrame
        Columns ``trial, protocol, instrument, pose, pose_class, n_picked, success,
        false_alarm, study, scene, batch, added_angle_deg, misalignment_deg, failure,
        duration_s`` (the last sample's time); one row per trace, in the order given.

    Raises
    ------
    ValueError
        Naming the file: a per-trial column that changes within the file, an unknown study or
        failure cause, a failure cause on a success (or none on a failure), a non-integer scene
        or batch, a negative misalignment; two files with the same trial id or the same
        (study, protocol, instrument, added angle, scene).
    """
    if len(traces) != len(sources):
        raise ValueError(f"trial_outcomes: {len(traces)} traces but {len(sources)} sources")
    rows = [_row(trace, str(source)) for trace, source in zip(traces, sources, strict=True)]
    table = pd.DataFrame(rows)
    table = _default_scenes(table)
    _check_unique(table, ["trial"], "trial id")
    _check_unique(table, ["protocol", *PAIR_KEY], "protocol, study, instrument, angle and scene")
    table["scene"] = table["scene"].astype(int)
    return table.drop(columns="source")


def with_true_pose(outcomes: pd.DataFrame, trials_path: str | os.PathLike) -> pd.DataFrame:
    """`outcomes` with ``pose_class`` set from the ``true_pose`` column of the rig's trial table.

    Parameters
    ----------
    outcomes : pandas.DataFrame
        :func:`trial_outcomes` output.
    trials_path : path-like
        CSV with at least the columns ``trial, true_pose``, one row per trial.

    Raises
    ------
    ValueError
        Naming the file: unreadable, lacking a column, or lacking a trial of `outcomes`.
    """
    try:
        truth = pd.read_csv(trials_path, usecols=["trial", "true_pose"], dtype=str)
    except (FileNotFoundError, ValueError, pd.errors.ParserError) as error:
        raise ValueError(f"{trials_path}: no readable trial, true_pose columns ({error})") from None
    poses = truth.drop_duplicates("trial").set_index("trial")["true_pose"]
    missing = sorted(set(outcomes["trial"]) - set(poses.index))
    if missing:
        raise ValueError(f"{trials_path}: no row for trial(s) {missing[:4]} of the traces")
    return outcomes.assign(pose_class=outcomes["trial"].map(poses).to_numpy())


def _row(trace: pd.DataFrame, source: str) -> dict:
    row = {
        column: _constant(trace, column, source)
        for column in ("trial", "protocol", "instrument", "pose", "n_picked")
    }
    row["trial"], row["pose"] = str(row["trial"]), str(row["pose"])
    row["n_picked"] = int(row["n_picked"])
    row["success"], row["false_alarm"] = row["n_picked"] >= 1, row["n_picked"] > 1
    row["pose_class"] = (
        str(_constant(trace, "true_pose", source)) if "true_pose" in trace else row["pose"]
    )
    row["study"] = str(_constant(trace, "study", source)) if "study" in trace else "paper"
    if row["study"] not in STUDIES:
        raise ValueError(f"{source}: study {row['study']!r} is not one of {STUDIES}")
    for column in _INTEGER:
        value = _number(trace, column, source)
        if value is not None and value != int(value):
            raise ValueError(f"{source}: {column} must be an integer, got {value}")
        row[column] = None if value is None else int(value)
    row["batch"] = 0 if row["batch"] is None else row["batch"]
    row["added_angle_deg"] = _number(trace, "added_angle_deg", source) or 0.0
    misalignment = _number(trace, "misalignment_deg", source, empty_ok=True)
    if misalignment is not None and misalignment < 0:
        raise ValueError(f"{source}: misalignment_deg must be >= 0, got {misalignment}")
    row["misalignment_deg"] = np.nan if misalignment is None else misalignment
    row["failure"] = _failure(trace, row["success"], source)
    row["duration_s"] = float(trace["time_s"].to_numpy()[-1])  # seconds since the trial's start
    row["source"] = source
    return row


def _constant(trace: pd.DataFrame, column: str, source: str):
    # The column's one value (None when every cell is empty); plain numpy: the stage reads a
    # thousand traces, and pandas' per-call overhead dominated.
    values = trace[column].to_numpy()
    empty = pd.isna(values)
    if empty.all():
        return None
    if empty.any() or not (values == values[0]).all():
        raise ValueError(f"{source}: column {column!r} must be constant within a trial's trace")
    return values[0]


def _number(trace: pd.DataFrame, column: str, source: str, *, empty_ok: bool = False):
    if column not in trace:
        return None
    value = _constant(trace, column, source)
    if value is None:
        if empty_ok:
            return None
        raise ValueError(f"{source}: column {column!r} is empty")
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = float("nan")
    if not np.isfinite(number):
        raise ValueError(f"{source}: column {column!r} must be a finite number, got {value!r}")
    return number


def _failure(trace: pd.DataFrame, success: bool, source: str) -> str:
    if "failure" not in trace:
        return "" if success else UNRECORDED
    cause = _constant(trace, "failure", source)
    cause = "" if cause is None else str(cause)  # pandas reads an empty cell as NaN
    if success and cause:
        raise ValueError(f"{source}: failure {cause!r} on a successful trial (n_picked >= 1)")
    if not success and cause not in FAILURES:
        raise ValueError(
            f"{source}: a failed trial (n_picked = 0) needs a failure cause in {FAILURES}, "
            f"got {cause!r}"
        )
    return cause


def _default_scenes(table: pd.DataFrame) -> pd.DataFrame:
    # A log without scene ids: the k-th trial of a protocol and instrument (by file name) is
    # scene k, which pairs the k-th RG pick with the k-th OLG pick of that type.
    missing = table["scene"].isna()
    if missing.any():
        order = table[missing].sort_values("source")
        index = order.groupby(["study", "protocol", "instrument"]).cumcount()
        table.loc[index.index, "scene"] = index
    return table


def _check_unique(table: pd.DataFrame, columns: list[str], what: str) -> None:
    repeated = table[table.duplicated(columns, keep=False)]
    if len(repeated):
        raise ValueError(
            f"traces: the same {what} in more than one file: {sorted(repeated['source'])[:4]}"
        )

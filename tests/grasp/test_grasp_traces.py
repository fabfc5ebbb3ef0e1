from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rsn.grasp.analysis.contact_peaks import contact_peaks
from rsn.grasp.analysis.outcomes import trial_outcomes
from rsn.grasp.analysis.protocol_summary import protocol_summary
from rsn.grasp.analysis.traces import COLUMNS, read_trace, read_traces, write_trace

SAMPLE = Path(__file__).parent / "data" / "sample_trace.csv"


def test_committed_sample_trace_replays():
    trace = read_trace(SAMPLE)
    assert list(trace.columns[: len(COLUMNS)]) == list(COLUMNS)
    summary = trial_outcomes([trace], [SAMPLE])
    assert summary.loc[0, "protocol"] == "rg"
    assert summary.loc[0, "n_picked"] == 1 and bool(summary.loc[0, "success"])
    rates = protocol_summary(summary)
    assert rates["success_rate"] == 1.0 and rates["false_alarm_rate"] == 0.0
    # A reactive trial: a first contact, at least one correction, the final stable contact.
    assert len(contact_peaks(trace)) >= 2
    assert {"contact", "correct", "grasp", "lift", "release"} <= set(trace["phase"])


def _write(tmp_path: Path, trace: pd.DataFrame, name: str = "bad.csv") -> Path:
    path = tmp_path / name
    trace.to_csv(path, index=False)
    return path


def test_missing_column_is_an_error_naming_the_file(tmp_path):
    path = _write(tmp_path, pd.read_csv(SAMPLE).drop(columns=["f_left"]))
    with pytest.raises(ValueError, match=rf"{path}: trace lacks column\(s\) \['f_left'\]"):
        read_trace(path)


def test_nan_is_an_error_naming_file_column_and_row(tmp_path):
    trace = pd.read_csv(SAMPLE)
    trace.loc[3, "raw_up"] = np.nan
    path = _write(tmp_path, trace)
    with pytest.raises(ValueError, match=rf"{path}: column 'raw_up' has 1 missing .* row 4"):
        read_trace(path)


def test_out_of_order_time_is_an_error(tmp_path):
    trace = pd.read_csv(SAMPLE)
    trace.loc[5, "time_s"], trace.loc[6, "time_s"] = trace.loc[6, "time_s"], trace.loc[5, "time_s"]
    path = _write(tmp_path, trace)
    with pytest.raises(ValueError, match=rf"{path}: time_s is not strictly increasing"):
        read_trace(path)


def test_outcome_must_be_constant_and_forces_in_range(tmp_path):
    trace = pd.read_csv(SAMPLE)
    trace.loc[0, "n_picked"] = 3
    with pytest.raises(ValueError, match="'n_picked' must be constant"):
        read_trace(_write(tmp_path, trace))
    trace = pd.read_csv(SAMPLE)
    trace.loc[0, "f_up"] = 1.5
    with pytest.raises(ValueError, match=r"in \[0, 1\]"):
        read_trace(_write(tmp_path, trace))


def test_write_read_round_trip_and_folder(tmp_path):
    trace = read_trace(SAMPLE)
    write_trace(tmp_path / "a.csv", trace)
    again = read_traces(tmp_path)
    assert len(again) == 1
    pd.testing.assert_frame_equal(again[0][list(COLUMNS)], trace[list(COLUMNS)], rtol=1e-5)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(ValueError, match="holds no"):
        read_traces(empty)

"""Per-trial outcomes from traces: the rig's per-trial columns, a robot log's defaults, errors."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from trace_factory import study_trace, trace

from rsn.grasp.analysis.outcomes import trial_outcomes, with_true_pose
from rsn.grasp.analysis.traces import read_trace, write_trace


def _read_back(tmp_path: Path, frames: dict[str, pd.DataFrame]) -> pd.DataFrame:
    paths = []
    for stem, frame in frames.items():
        path = tmp_path / f"{stem}.csv"
        write_trace(path, frame)
        paths.append(path)
    return trial_outcomes([read_trace(p) for p in paths], paths)


def test_rig_columns_are_read_and_an_empty_failure_is_a_success(tmp_path):
    frames = dict(
        [
            study_trace("powered", "rg", "scalpel", 7, 2, batch=1, misalignment_deg=1.5),
            study_trace("powered", "olg", "scalpel", 7, 0, batch=1, failure="no_contact"),
        ]
    )
    table = _read_back(tmp_path, frames).set_index("protocol")
    assert table.loc["rg", "study"] == "powered" and table.loc["rg", "scene"] == 7
    assert table.loc["rg", "success"] and table.loc["rg", "false_alarm"]
    assert table.loc["rg", "failure"] == "" and table.loc["olg", "failure"] == "no_contact"
    assert table.loc["rg", "misalignment_deg"] == 1.5 and table.loc["olg", "batch"] == 1


def test_a_robot_log_without_rig_columns_gets_the_documented_defaults(tmp_path):
    # The k-th trial of a protocol and type (by file name) is scene k of the paper study.
    frames = {
        f"{p}_hemostat_{k}": trace(p, "hemostat", picked, trial=f"{p}_hemostat_{k}")
        for p, outcomes in (("rg", [1, 0, 1]), ("olg", [0, 0, 1]))
        for k, picked in enumerate(outcomes)
    }
    table = _read_back(tmp_path, frames).set_index("trial")
    assert set(table["study"]) == {"paper"} and set(table["batch"]) == {0}
    assert table.loc["rg_hemostat_2", "scene"] == 2 and table.loc["olg_hemostat_0", "scene"] == 0
    assert table.loc["rg_hemostat_1", "failure"] == "unrecorded"
    assert table.loc["rg_hemostat_0", "failure"] == ""
    assert np.isnan(table["misalignment_deg"]).all()
    assert (table["pose_class"] == "flat").all()


@pytest.mark.parametrize(
    ("column", "value", "message"),
    [
        ("study", "pilot", "study 'pilot' is not one of"),
        ("failure", "weak_hold", "failure 'weak_hold' on a successful trial"),
        ("scene", 1.5, "scene must be an integer"),
        ("misalignment_deg", -2.0, "misalignment_deg must be >= 0"),
    ],
)
def test_bad_per_trial_values_name_the_file(tmp_path, column, value, message):
    stem, frame = study_trace("powered", "rg", "babcock", 1, 1)
    frame[column] = value
    with pytest.raises(ValueError, match=rf"{stem}\.csv: {message}"):
        _read_back(tmp_path, {stem: frame})


def test_a_failure_needs_a_known_cause_and_columns_stay_constant(tmp_path):
    stem, frame = study_trace("powered", "olg", "babcock", 1, 0, failure="dropped")
    with pytest.raises(ValueError, match=r"needs a failure cause in \('no_contact'"):
        _read_back(tmp_path, {stem: frame})
    stem, frame = study_trace("powered", "olg", "babcock", 1, 1)
    frame.loc[2, "batch"] = 3
    with pytest.raises(ValueError, match=rf"{stem}\.csv: column 'batch' must be constant"):
        _read_back(tmp_path, {stem: frame})


def test_two_files_of_one_scene_and_protocol_are_an_error(tmp_path):
    _, first = study_trace("powered", "rg", "babcock", 4, 1)
    second = first.assign(trial="copy")
    with pytest.raises(ValueError, match="the same protocol, study, instrument, angle and scene"):
        _read_back(tmp_path, {"a": first, "b": second})
    with pytest.raises(ValueError, match="the same trial id"):
        _read_back(tmp_path, {"a": first, "b": first})


def test_the_rigs_trial_table_gives_the_true_pose_class(tmp_path):
    frames = dict(study_trace("powered", p, "scissors", 3, 1, pose="flat") for p in ("rg", "olg"))
    table = _read_back(tmp_path, frames)
    trials = tmp_path / "trials.csv"
    pd.DataFrame({"trial": list(frames), "true_pose": ["standing", "flat"], "n_picked": 1}).to_csv(
        trials, index=False
    )
    poses = with_true_pose(table, trials).set_index("trial")["pose_class"]
    assert poses.to_dict() == dict(zip(frames, ["standing", "flat"], strict=True))
    pd.DataFrame({"trial": list(frames)[:1], "true_pose": ["flat"]}).to_csv(trials, index=False)
    with pytest.raises(ValueError, match=rf"{trials}: no row for trial\(s\) \['powered_olg_"):
        with_true_pose(table, trials)
    pd.DataFrame({"trial": list(frames)}).to_csv(trials, index=False)
    with pytest.raises(ValueError, match=f"{trials}: no readable trial, true_pose columns"):
        with_true_pose(table, trials)

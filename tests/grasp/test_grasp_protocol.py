"""A scene under both protocols: deterministic, paired, and the positive control."""

import pytest

from rsn.grasp.studies.paired_scene import FAILURES, SceneSpec, run_scene
from rsn.grasp.studies.positive_control import control_trial


def test_a_scene_is_deterministic_and_each_protocol_starts_from_the_same_state(
    rig_grasp, rig_calibration
):
    gains, calibration = rig_calibration
    spec = SceneSpec("powered", "hemostat", 0, 0)
    both = run_scene(spec, ["olg", "rg"], rig_grasp, 1, calibration, gains, 0.0075)
    alone = run_scene(spec, ["rg"], rig_grasp, 1, calibration, gains, 0.0075)
    assert both[1][0].equals(alone[0][0])  # RG after OLG = RG alone: a fresh world each
    for trace, summary in both:
        assert summary["failure"] in ("", *FAILURES)
        assert (summary["failure"] == "") == (summary["n_picked"] >= 1)
        assert trace["trial"].nunique() == 1 and trace["failure"].nunique() == 1
        assert {"move", "approach", "grasp", "lift", "transfer", "release"} <= set(trace["phase"])
        assert 0 <= summary["misalignment_deg"] <= 90
    assert both[0][1]["pose_error_deg"] == both[1][1]["pose_error_deg"]  # same pose error


@pytest.mark.parametrize(
    "name, about", [("retractor", "long"), ("hemostat", "across"), ("scissors", "across")]
)
def test_positive_control_rg_aligns_a_face_tilted_20_degrees_and_picks_where_olg_fails(
    rig_grasp, rig_calibration, name, about
):
    # Of the control's ten cases at 20 degrees (5 types x 2 tilt axes) OLG fails five; RG
    # picks all ten. OLG presses as RG does, so its face meets the steel at the tilt less the
    # mount's seating: about 2 degrees at the guarded press (~2 N at the rim on 0.51 N m/rad).
    gains, calibration = rig_calibration
    olg = control_trial("olg", name, rig_grasp, calibration, gains, tilt_deg=20, about=about)
    rg = control_trial("rg", name, rig_grasp, calibration, gains, tilt_deg=20, about=about)
    assert rg["misalignment_deg"] <= 3.0 and rg["n_picked"] == 1 and rg["corrections"] >= 1
    assert olg["n_picked"] == 0 and olg["failure"] in FAILURES
    assert 16.0 <= olg["misalignment_deg"] <= 19.0 and olg["corrections"] == 0

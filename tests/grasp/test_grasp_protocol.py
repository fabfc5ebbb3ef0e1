"""A scene under both protocols: deterministic, paired, and the positive control."""

import pytest

from rsn.grasp.analysis.outcomes import FAILURES
from rsn.grasp.studies.paired_scene import SceneSpec, run_scene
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


def test_every_protocol_name_has_one_controller_and_the_schema_and_trace_format_agree():
    from rsn.grasp.analysis.traces import PROTOCOLS
    from rsn.grasp.control.protocols import CONTROLLERS, controller
    from rsn.pipeline.schema import RULES

    assert set(CONTROLLERS) == set(PROTOCOLS)
    for key in ("grasp.protocols", "grasp.tray.protocols"):
        assert set(RULES[key].choices) == set(PROTOCOLS), key
    assert all(controller(name).name == name for name in PROTOCOLS)
    with pytest.raises(ValueError, match="'vacuum': no controller; known"):
        controller("vacuum")


def test_a_protocol_that_lifts_as_another_branches_from_it_in_the_same_scene():
    from rsn.grasp.studies.paired_scene import _branches

    assert _branches(["olg", "rg", "arg"]) == [["olg"], ["rg", "arg"]]
    assert _branches(["arg", "olg", "rg"]) == [["olg"], ["rg", "arg"]]
    assert _branches(["arg"]) == [["arg"]] and _branches(["olg"]) == [["olg"]]


def test_a_controller_without_an_approach_cannot_be_built():
    from rsn.grasp.control import protocols

    class Incomplete(protocols.Controller):
        name = "incomplete"

    with pytest.raises(TypeError, match="approach"):
        Incomplete()


def test_a_new_protocol_is_one_controller_class(rig_grasp, rig_calibration, monkeypatch):
    # A controller that never approaches: the magnet switches on at the standoff, touching
    # nothing, so the pick fails with no contact; everything else of the scene is as for RG.
    from rsn.grasp.control import protocols

    class Hover(protocols.Controller):
        name = "hover"

        def approach(self, pick, *, standoff):
            return 0, False

    monkeypatch.setitem(protocols.CONTROLLERS, "hover", Hover())
    gains, calibration = rig_calibration
    spec = SceneSpec("powered", "hemostat", 0, 0)
    (hover_trace, hover), (_, rg) = run_scene(
        spec, ["hover", "rg"], rig_grasp, 1, calibration, gains, 0.0075
    )
    assert hover["protocol"] == "hover" and hover["n_picked"] == 0
    assert hover["failure"] == "no_contact" and hover["contact"] is False
    assert "approach" not in set(hover_trace["phase"]) and hover["pose"] == rg["pose"]

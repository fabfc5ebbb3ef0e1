"""Sensing tilt: the theta-to-tilt mapping on analytic cases, the magnet's circuit, the bench."""

import numpy as np
import pytest

from rsn.grasp.control.forces import contact_angle, contact_normal, face_tilt
from rsn.grasp.grasp_sensing_bench import _probe_case, summarise
from rsn.grasp.sim.magnet import MagnetParams, element_pulls, holding_curve

MAGNET = MagnetParams(
    holding_force=25.0,
    gap_scale=0.0006,
    material=0.7,
    saturation_thickness=0.001,
    friction=0.2,
    propagation_force=0.5,
    reach=0.015,
)


@pytest.mark.parametrize("tilt_deg, azimuth_deg", [(0.5, 0), (2, 45), (3, 200), (1, 300)])
def test_face_tilt_inverts_a_seated_disc_analytically(tilt_deg, azimuth_deg):
    # A disc seated flush at tilt a about axis u (wrist frame) compresses the sensor at
    # direction d by r_s * (u x d) . z * tan(a), on top of an even press: its normalised
    # forces are (P/4 + k r_s tan(a) (u x d).z) / span. face_tilt must return a and u.
    k, r_s, span, press = 4000.0, 0.008, 2.0, 3.0
    azimuth = np.radians(azimuth_deg)
    axis = np.array([np.cos(azimuth), np.sin(azimuth), 0.0])
    directions = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]], float)
    along = np.cross(axis, directions)[:, 2]
    forces = (press / 4 + k * r_s * np.tan(np.radians(tilt_deg)) * along) / span
    tilt, turn_axis = face_tilt(forces, span / (k * r_s))
    assert np.degrees(tilt) == pytest.approx(tilt_deg, rel=1e-9)
    np.testing.assert_allclose(turn_axis, axis, atol=1e-9)


def test_even_forces_read_flush_and_one_sided_forces_read_towards_that_side():
    assert contact_angle(contact_normal(np.full(4, 0.3))) == pytest.approx(0.0)
    tilt, axis = face_tilt(np.array([0.6, 0.0, 0.3, 0.3]), 1.0)
    assert tilt > 0 and axis @ [0.0, -1.0, 0.0] > 0.99  # up pressed: turn about -y


def test_magnet_pull_falls_with_the_gap_and_saturates_in_thin_steel():
    curve = holding_curve(np.array([0.0, 0.25, 1.0]), MAGNET)
    assert curve[0] == pytest.approx(17.5)
    assert 0.45 < curve[1] / curve[0] < 0.55 and curve[2] / curve[0] < 0.15
    gaps, areas = np.zeros(4), np.full(4, 0.25)
    thick, _ = element_pulls(gaps, areas, np.array([7, 7, 7, 7]), {7: 0.004}, MAGNET)
    thin, flux = element_pulls(gaps, areas, np.array([7, 7, 7, 7]), {7: 0.0005}, MAGNET)
    assert thick.sum() == pytest.approx(17.5) and flux[7] == pytest.approx(0.5)
    assert thin.sum() == pytest.approx(17.5 * 0.25)
    half, _ = element_pulls(gaps, areas, np.array([7, 7, -1, -1]), {7: 0.004}, MAGNET)
    assert half.sum() == pytest.approx(17.5 / 2)


@pytest.mark.parametrize(
    "surface, tilt, azimuth", [("plate", 0.0, 0.0), ("plate", 15.0, 45.0), ("hemostat", 10.0, 90.0)]
)
def test_the_bench_measures_tilt_and_ends_aligned(
    rig_grasp, rig_calibration, surface, tilt, azimuth
):
    _, calibration = rig_calibration
    case = {"surface": surface, "true_tilt_deg": tilt, "azimuth_deg": azimuth}
    row = _probe_case(case, rig_grasp, 1, calibration)
    assert abs(row["estimated_tilt_deg"] - tilt) < 1.5
    assert row["aligned_deg"] <= 2.5  # the servo stops at 1.5 degrees estimated


def test_bench_summary_on_known_rows():
    import pandas as pd

    table = pd.DataFrame(
        {
            "surface": ["plate"] * 4,
            "true_tilt_deg": [0.0, 10.0, 20.0, 30.0],
            "azimuth_deg": [0.0] * 4,
            "estimated_tilt_deg": [1.0, 9.0, 22.0, 0.0],
            "aligned_deg": [0.5] * 4,
        }
    )
    summary = summarise(table, max_tilt_deg=20)
    assert summary["probes"] == 3 and summary["tilt_error_median_deg"] == 1.0
    assert summary["tilt_correlation"] > 0.99
    with pytest.raises(ValueError, match="no probes"):
        summarise(table.iloc[:0], max_tilt_deg=20)

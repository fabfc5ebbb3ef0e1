import numpy as np
import pytest

from rsn.grasp.control.forces import Calibration, contact_angle, contact_normal, normalise


def test_normalise_is_eq6_with_clipping():
    calibration = Calibration(np.array([1.0, 2.0, 0.0, 1.0]), np.array([3.0, 4.0, 1.0, 5.0]))
    raw = np.array([[0.5, 3.0, 0.25, 9.0], [2.0, 2.0, 1.0, 3.0]])
    expected = np.array([[0.0, 0.5, 0.25, 1.0], [0.5, 0.0, 1.0, 0.5]])
    np.testing.assert_allclose(normalise(raw, calibration), expected)


def test_calibration_with_max_not_above_min_names_the_sensor():
    with pytest.raises(ValueError, match=r"maximum <= minimum.*\['down'\]"):
        Calibration(np.array([1.0, 2.0, 1.0, 1.0]), np.array([2.0, 2.0, 3.0, 4.0]))
    with pytest.raises(ValueError, match="4 finite"):
        Calibration(np.array([1.0, np.nan, 1.0, 1.0]), np.ones(4) * 5)


def test_even_forces_give_the_z_axis():
    normal = contact_normal(np.full(4, 0.6))
    np.testing.assert_allclose(normal, [0.0, 0.0, 1.0], atol=1e-12)
    assert contact_angle(normal) == pytest.approx(0.0, abs=1e-9)


def test_plane_fit_slope_gives_the_angle():
    # F = a x + b y + c over (1,0), (-1,0), (0,1), (0,-1):
    # a = (up - down) / 2, b = (left - right) / 2.
    forces = np.array([1.0, 0.0, 0.5, 0.5])
    normal = contact_normal(forces)
    np.testing.assert_allclose(normal, np.array([-0.5, 0.0, 1.0]) / np.hypot(0.5, 1.0))
    assert np.degrees(contact_angle(normal)) == pytest.approx(np.degrees(np.arctan(0.5)))
    tilted = contact_normal(np.array([0.2, 0.2, 0.9, 0.1]))
    assert tilted[1] < 0 and abs(tilted[0]) < 1e-12

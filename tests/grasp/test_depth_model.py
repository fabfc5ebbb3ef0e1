"""The depth statistics on images with known answers, the camera models, and the fit."""

from __future__ import annotations

import json
from dataclasses import asdict, replace

import cv2
import numpy as np
import pytest

from rsn.grasp.grasp_depth_model import Field, fit, synthetic_statistics
from rsn.grasp.perception import depth_statistics as ds
from rsn.grasp.perception.depth_model import (
    KinectParams,
    camera_settings,
    depth_image,
    kinect_image,
)

SETTINGS = ds.Settings(
    patch=8,
    edge_profile_px=10,
    edge_spacing_px=4,
    min_step=4.0,
    min_step_grey=30,
    ring_px=(4, 14),
    edge_px=3,
)
SHAPE = (120, 160)


def _disc(radius: float, shape=SHAPE) -> np.ndarray:
    rows, cols = np.indices(shape)
    return (rows - shape[0] / 2) ** 2 + (cols - shape[1] / 2) ** 2 <= radius**2


def test_white_noise_reads_as_its_std_and_uncorrelated():
    noise = np.random.default_rng(0).normal(0.0, 3.0, SHAPE)
    image = np.round(128 + noise).astype(np.uint8)
    tray = np.ones(SHAPE, bool)
    stats, patches = ds.measure(image, tray, [], SETTINGS)
    # A plane fit over 64 pixels leaves 61 degrees of freedom; rounding adds 1/12 level^2.
    expected = np.sqrt((9 + 1 / 12) * 61 / 64)
    assert stats["patch_noise"] == pytest.approx(expected, rel=0.06)
    assert stats["pixel_noise"] == pytest.approx(np.sqrt(9 + 1 / 12), rel=0.05)
    for lag in ds.LAGS:
        assert abs(stats[f"autocorrelation_{lag}"]) < 0.06
    assert patches.size == (SHAPE[0] // 8) * (SHAPE[1] // 8)


def test_smooth_noise_is_correlated_and_decays_with_lag():
    noise = cv2.GaussianBlur(np.random.default_rng(1).normal(0.0, 20.0, SHAPE), (0, 0), 2.0)
    image = np.round(128 + noise).astype(np.uint8)
    stats, _ = ds.measure(image, np.ones(SHAPE, bool), [], SETTINGS)
    correlations = [stats[f"autocorrelation_{lag}"] for lag in ds.LAGS]
    assert correlations[0] > 0.75
    assert all(a > b for a, b in zip(correlations, correlations[1:], strict=False))


def test_edge_rise_of_a_blurred_step_is_2_56_sigma():
    # A 10-90 % rise of a Gaussian-blurred step is 2 x 1.2816 sigma.
    pile = _disc(30)
    height = cv2.GaussianBlur(np.where(pile, 168.0, 128.0), (0, 0), 2.0)
    image = np.round(height).astype(np.uint8)
    noise_floor = np.round(128 + np.random.default_rng(2).normal(0, 0.5, SHAPE)).astype(np.uint8)
    image = np.where(_disc(45), image, noise_floor)
    stats, _ = ds.measure(image, ~_disc(45), [(pile, False)], SETTINGS)
    assert stats["edge_rise_depth"] == pytest.approx(2 * 1.2816 * 2.0, abs=0.5)


def test_standout_is_taken_above_the_tilted_tray_plane():
    rows, cols = np.indices(SHAPE)
    tray_level = 100 + 0.2 * cols + 0.1 * rows  # a camera looking at the tray askew
    box = (np.abs(rows - 60) < 6) & (np.abs(cols - 80) < 30)
    image = np.round(np.where(box, tray_level + 10, tray_level)).astype(np.uint8)
    tray = ~cv2.dilate(box.astype(np.uint8), np.ones((13, 13), np.uint8)).astype(bool)
    stats, _ = ds.measure(image, tray, [(box, True)], SETTINGS)
    assert stats["standout_isolated"] == pytest.approx(10, abs=0.6)
    assert stats["standout_isolated_spread"] < 1.5
    assert np.isnan(stats["standout_pile"])


def test_holes_on_the_boundary_band_have_edge_share_one():
    pile = _disc(30)
    image = np.full(SHAPE, 150, np.uint8)
    ring = pile & ~cv2.erode(pile.astype(np.uint8), np.ones((5, 5), np.uint8)).astype(bool)
    image[ring & (np.indices(SHAPE)[1] % 3 == 0)] = 0
    stats, _ = ds.measure(image, ~_disc(40), [(pile, True)], SETTINGS)
    assert stats["invalid_edge_share"] == pytest.approx(1.0)
    assert 0 < stats["invalid_instrument"] < 0.2


def test_jpeg_quality_is_read_from_the_quantisation_table(tmp_path):
    image = np.random.default_rng(3).integers(0, 255, (64, 64), dtype=np.uint8)
    for quality in (50, 80, 95):
        path = tmp_path / f"q{quality}.jpg"
        cv2.imwrite(str(path), image, [cv2.IMWRITE_JPEG_QUALITY, quality])
        assert ds.jpeg_quality(path) == quality
    png = tmp_path / "x.png"
    cv2.imwrite(str(png), image)
    with pytest.raises(ValueError, match=r"x\.png: no JPEG quantisation table"):
        ds.jpeg_quality(png)


def test_real_depth_is_turned_over_keeping_holes():
    depth = np.array([[0, 1, 200, 255]], np.uint8)
    np.testing.assert_array_equal(ds.real_height_levels(depth), [[0, 255, 56, 1]])


CAMERA = {"depth_offset": 128, "depth_levels_per_mm": 1.0, "depth_noise": 1.0}
PARAMS = KinectParams(
    steel_gain=0.5,
    steel_bias_mm=-1.0,
    blur_px=0.0,
    noise_levels=0.0,
    noise_correlation_px=0.0,
    white_levels=0.0,
    invalid_edge=0.0,
    invalid_core=0.0,
    edge_px=2,
    jpeg_quality=100,
)


def test_ideal_model_is_height_plus_white_noise_as_before():
    height = np.random.default_rng(4).uniform(0, 0.02, SHAPE)
    ours = depth_image(height, np.full(SHAPE, -1), {**CAMERA, "model": "ideal"}, _rng(5))
    levels = 128 + height * 1000 + _rng(5).normal(0.0, 1.0, SHAPE)
    np.testing.assert_array_equal(ours, np.clip(np.round(levels), 1, 255).astype(np.uint8))


def test_kinect_steel_reads_washed_out_and_holes_fall_where_asked():
    height = np.where(_disc(20), 0.010, 0.0)
    label = np.where(_disc(20), 0, -1)
    image = kinect_image(height, label, PARAMS, _rng(6), offset=128, levels_per_mm=1.0)
    # 10 mm of steel at gain 0.5 and bias -1 mm reads 4 levels above the tray.
    assert np.median(image[_disc(15)]) == pytest.approx(132, abs=1)
    assert np.median(image[~_disc(25)]) == pytest.approx(128, abs=1)
    holed = kinect_image(
        height, label, replace(PARAMS, invalid_core=1.0), _rng(6), offset=128, levels_per_mm=1.0
    )
    assert np.all(holed[_disc(17)] <= 2)  # JPEG at 100 keeps a hole a hole
    rim = replace(PARAMS, invalid_edge=1.0)
    shadowed = kinect_image(height, label, rim, _rng(6), offset=128, levels_per_mm=1.0)
    band = _disc(22) & ~_disc(20.5)
    assert np.mean(shadowed[band] <= 2) > 0.9 and np.all(shadowed[_disc(17)] > 100)


def test_kinect_rejects_bad_parameters_naming_the_key():
    bad = {**asdict(PARAMS), "invalid_edge": 1.5}
    with pytest.raises(ValueError, match=r"grasp\.camera\.kinect\.invalid_edge=1\.5"):
        KinectParams.from_config(bad)
    with pytest.raises(ValueError, match=r"grasp\.camera\.model='tof'"):
        depth_image(np.zeros(SHAPE), np.full(SHAPE, -1), {**CAMERA, "model": "tof"}, _rng(0))


def test_camera_settings_reads_the_fitted_parameters(tmp_path):
    path = tmp_path / "depth_model.json"
    assert camera_settings({**CAMERA, "model": "ideal"}, path)["model"] == "ideal"
    with pytest.raises(ValueError, match="depth_model.json: missing; run stage grasp_depth_model"):
        camera_settings({**CAMERA, "model": "kinect"}, path)
    path.write_text(json.dumps({"parameters": asdict(PARAMS)}))
    camera = camera_settings({**CAMERA, "model": "kinect"}, path)
    assert camera["kinect"] == asdict(PARAMS)


def _rng(seed: int) -> np.random.Generator:
    return np.random.default_rng(seed)


def _fields() -> list[Field]:
    fields = []
    for k in range(4):
        rows, cols = np.indices(SHAPE)
        isolated = k % 2 == 0
        bar = (np.abs(rows - 60) < (5 if isolated else 14)) & (np.abs(cols - 80 - 3 * k) < 40)
        height = np.where(bar, 0.003 if isolated else 0.02, 0.0)
        grown = cv2.dilate(bar.astype(np.uint8), np.ones((7, 7), np.uint8)).astype(bool)
        tray = ~cv2.dilate(grown.astype(np.uint8), np.ones((13, 13), np.uint8)).astype(bool)
        fields.append(Field(height, np.where(bar, 0, -1), tray, [(grown, isolated)]))
    return fields


def test_fit_recovers_the_parameters_that_made_the_target():
    # Targets made by the model itself at grid values, on the fit's own noise draws: the fit
    # must land on them (what it would do on the dataset if the model were exactly right).
    truth = replace(
        PARAMS,
        steel_gain=0.6,
        steel_bias_mm=-1.0,
        blur_px=1.5,
        noise_levels=1.2,
        noise_correlation_px=1.5,
        white_levels=0.2,
        jpeg_quality=95,
    )
    fields = _fields()
    bare = [Field(np.zeros(SHAPE), np.full(SHAPE, -1), np.ones(SHAPE, bool), [])] * 4
    key = (0, "grasp", "depth-model", "fit-noise")
    camera = {**CAMERA, "model": "kinect", "kinect": asdict(truth)}
    target = dict(zip(ds.STATISTICS, [0.0] * len(ds.STATISTICS), strict=True))
    for subset in (fields, bare):
        results = synthetic_statistics(subset, camera, SETTINGS, key)
        for name in ds.STATISTICS:
            values = [r[0][name] for r in results]
            if np.isfinite(values).any() and (subset is bare) == name.startswith(
                ("patch", "pixel", "autocorrelation")
            ):
                target[name] = float(np.nanmean(values))
    target["invalid_instrument"], target["invalid_edge_share"] = 0.0, 0.5
    spread = dict.fromkeys(ds.STATISTICS, 0.05)
    grid = {
        "noise_levels": [0.8, 1.2, 1.6],
        "noise_correlation_px": [0.5, 1.5, 2.5],
        "white_levels": [0.0, 0.2, 0.4],
        "blur_px": [0.5, 1.5, 2.5],
        "steel_gain": [0.2, 0.6, 1.0],
        "steel_bias_mm": [-2.0, -1.0, 0.0],
    }
    fitted = fit(fields, {**CAMERA}, SETTINGS, target, spread, grid, 0, 95, 2, 1)
    assert fitted.noise_levels == pytest.approx(1.2, abs=0.05)
    assert fitted.noise_correlation_px == pytest.approx(1.5, abs=0.1)
    assert fitted.white_levels == pytest.approx(0.2, abs=0.05)
    assert fitted.blur_px == pytest.approx(1.5)
    # One thickness of isolated steel, read in whole levels, does not tell gain and bias
    # apart: the fit must reproduce what they make, the standouts.
    camera = {**CAMERA, "model": "kinect", "kinect": asdict(fitted)}
    results = synthetic_statistics(fields, camera, SETTINGS, key)
    for name in ("standout_isolated", "standout_isolated_spread"):
        assert np.nanmean([r[0][name] for r in results]) == pytest.approx(target[name], abs=0.5)
    assert fitted.invalid_edge == 0.0 and fitted.invalid_core == 0.0

"""The tray study's parts on known answers: the next-pile rule, the metrics, the windowed
camera view, and a small tray cleared in the rig."""

from dataclasses import replace

import numpy as np
import pandas as pd
import pybullet as pb
import pytest

from rsn.grasp.analysis.tray_metrics import tray_metrics
from rsn.grasp.figures.tray import remaining_curves
from rsn.grasp.perception.camera import camera_view, plan_approach
from rsn.grasp.sim.full_tray import (
    Tray,
    next_pile,
    on_tray,
    pile_masks,
    settled_tray,
    split_piles,
)
from rsn.grasp.sim.piles import build_world
from rsn.grasp.sim.world import RigParams, new_world
from rsn.grasp.studies.tray_clearing import clear_tray
from rsn.seeding import rng


def _piles():
    height = np.zeros((10, 10))
    label = np.full((10, 10), -1)
    label[0:3, 0:3], height[0:3, 0:3] = 0, 0.004  # pile 7: instrument 0, 4 mm
    label[5:8, 5:8], height[5:8, 5:8] = 1, 0.030  # pile 8: instrument 1, standing, 30 mm
    label[9, 9], height[9, 9] = 2, 0.050  # pile 9: one pixel showing, the highest
    return height, pile_masks(label, {7: [0], 8: [1], 9: [2]})


def test_next_pile_is_the_highest_visible_then_moves_on_from_failures():
    height, masks = _piles()
    assert next_pile(height, masks, {}, min_pixels=1) == 9
    assert next_pile(height, masks, {}, min_pixels=4) == 8
    assert next_pile(height, masks, {8: 2}, min_pixels=4) == 7
    assert next_pile(height, masks, {8: 1, 7: 1}, min_pixels=4) == 8
    assert next_pile(height, masks, {}, min_pixels=100) is None
    with pytest.raises(ValueError, match="pile 7: mask"):
        next_pile(height[:5], masks, {}, min_pixels=1)


def test_a_pile_come_apart_is_two_piles():
    label = np.full((8, 12), -1)
    label[1:3, 1:4] = 0  # pile 3: instrument 0 on the left,
    label[5:7, 8:11] = 2  # instrument 2 on the right, apart from it
    label[5:7, 4:7] = 1  # pile 4: instrument 1, touching nothing of pile 3
    parts = split_piles(label, {3: [0, 2], 4: [1]})
    assert parts == {300: [0], 301: [2], 400: [1]}


def test_on_tray_bounds():
    assert on_tray((0.0, 0.0, 0.01)) and not on_tray((0.3, 0.0, 0.01))
    assert not on_tray((0.0, 0.0, -0.02))


def _log() -> pd.DataFrame:
    rows = [
        # tray 0: one, none (no contact), a double, one and one dropped off the tray
        (0, 0, 1, 0, ""),
        (0, 1, 0, 0, "no_contact"),
        (0, 2, 2, 0, ""),
        (0, 3, 1, 1, ""),
        # tray 1: two singles
        (1, 0, 1, 0, ""),
        (1, 1, 1, 0, ""),
    ]
    frame = pd.DataFrame(rows, columns=["tray", "attempt", "picked", "dropped_off_tray", "failure"])
    return frame.assign(protocol="rg", duration_s=4.0)


def test_tray_metrics_on_a_hand_made_log():
    metrics = tray_metrics(_log(), instruments=31, resamples=500, confidence=0.95, seed=1)["rg"]
    assert metrics["trays"] == 2
    assert metrics["cleared_fraction"] == pytest.approx(round((4 / 31 + 2 / 31) / 2, 6))
    assert metrics["attempts_per_instrument"] == 1.0
    assert metrics["double_pick_rate"] == 0.2  # 1 double of 5 attempts that cleared
    assert metrics["dropped_off_tray"] == 0.5
    assert metrics["failure_rate_no_contact"] == round(1 / 6, 6)
    assert metrics["failure_rate_weak_hold"] == 0.0
    assert metrics["attempts_per_tray"] == 3.0 and metrics["time_per_tray_s"] == 12.0
    assert metrics["trays_cleared"] == 0.0
    # The bootstrap resamples the two trays: the interval spans the two trays' own values.
    assert metrics["cleared_fraction_ci"] == {"low": round(2 / 31, 6), "high": round(4 / 31, 6)}
    again = tray_metrics(_log(), instruments=31, resamples=500, confidence=0.95, seed=1)
    assert again["rg"] == metrics


def test_tray_metrics_reject_unknown_causes_and_impossible_counts():
    with pytest.raises(ValueError, match="unknown failure causes"):
        tray_metrics(
            _log().assign(failure="gremlins"), instruments=31, resamples=10, confidence=0.9, seed=1
        )
    with pytest.raises(ValueError, match="clears or drops more than 3"):
        tray_metrics(_log(), instruments=3, resamples=10, confidence=0.9, seed=1)


def test_remaining_curves_hold_the_last_count():
    log = _log()
    log["left_after"] = [30, 30, 28, 26, 30, 29]
    curves = remaining_curves(log, instruments=31)["rg"]
    np.testing.assert_array_equal(curves, [[31, 30, 30, 28, 26], [31, 30, 29, 29, 29]])


@pytest.fixture(scope="module")
def tray_zero(rig_grasp):
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    try:
        steps = int(round(rig_grasp["settle_s"] / params.time_step))
        return settled_tray(client, 0, 1, standing_fraction=0.4, settle_steps=steps)
    finally:
        pb.disconnect(client)


@pytest.mark.parametrize("model", ["ideal", "kinect"])
def test_windowed_view_plans_as_the_full_view(rig_grasp, tray_zero, model):
    camera = {**rig_grasp["camera"], "model": model}
    params = RigParams.from_config(rig_grasp["rig"])
    client = new_world(params)
    try:
        bodies, _ = build_world(client, tray_zero.layout, poses=tray_zero.poses, dynamic=set())
        for pile in sorted({p.pile for p in tray_zero.layout.placements}):
            members = [i for i, p in enumerate(tray_zero.layout.placements) if p.pile == pile]
            plans = []
            for margin in (None, 0.01):
                stream = rng(1, "test", pile)
                depth, mask, geometry = camera_view(
                    client, bodies, members, camera, stream, margin=margin
                )
                plan = plan_approach(
                    depth, mask, geometry, rig_grasp, 0.0082, stream, added_angle_deg=0, name="t"
                )
                plans.append((plan.aim, plan.rotation, plan.standing, mask))
            (aim, rotation, standing, mask), windowed = plans
            # Bullet's batched rays miss a grazing hit now and then: the plans differ by
            # microns, not more (Canny runs on the pile's neighbourhood only).
            np.testing.assert_allclose(windowed[0], aim, atol=1e-4)
            np.testing.assert_allclose(windowed[1], rotation, atol=2e-3)
            assert windowed[2] == standing
            assert (windowed[3] != mask).sum() <= 3
    finally:
        pb.disconnect(client)


@pytest.mark.slow  # a few picks in the rig, ~10 s of CPU
def test_rg_clears_a_tray_of_three(rig_grasp, rig_calibration, tray_zero):
    gains, calibration = rig_calibration
    layout = tray_zero.layout
    pile = max({p.pile for p in layout.placements}, key=lambda q: q != layout.target_pile)
    keep = [i for i, p in enumerate(layout.placements) if p.pile == pile][-3:]
    small = Tray(
        0,
        replace(layout, placements=[layout.placements[i] for i in keep]),
        [tray_zero.poses[i] for i in keep],
    )
    attempts, snapshots = clear_tray(
        small, "rg", rig_grasp, 1, calibration, gains, 0.0082, snapshot_every=1
    )
    assert sum(row["picked"] for row in attempts) == 3
    assert attempts[-1]["left_after"] == 0 and len(attempts) <= 9
    assert len(snapshots) == len(attempts) + 1 and snapshots[-1][1].max() < 1e-4  # bare tray

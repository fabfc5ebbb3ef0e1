"""One grasping trial in the rig, open-loop (OLG) or reactive (RG), and the sensor calibration.

A trial (paper, "Reactive Grasping Protocol" and experiment):

1. ``settle``: a seeded layout (:mod:`rsn.grasp.scene`) settles for ``settle_s`` with the end
   effector parked over the recognition pad.
2. The depth camera (:func:`rsn.grasp.rig.heightmap`, encoded to 8 bits like the dataset's depth
   images, with read-out noise) sees the target pile; its ground-truth mask plays the
   segmentation. :func:`rsn.grasp.pose.estimate_pose` gives the grasp point and ``sigma_h``;
   ``sigma_h > sigma_ref`` calls the pile standing.
3. The approach: a flat pile is approached from above; a standing one perpendicular to its face,
   whose tilt is the slope of the depth profile at the grasp end. The grasp point is moved
   ``inset_mm`` into the pile (the contour point is the pile's edge) and its height read from
   the depth image. Pose-estimate noise (``noise.position_mm``, ``noise.angle_deg``; see the
   config for their size and origin) perturbs the point and the approach axis.
4. ``move`` to ``standoff_mm`` off the grasp point along the axis; ``approach`` along it.
   OLG goes ``press_mm`` past the estimated surface (the compliant wrist caps the press) and
   grasps. RG stops at the first sample whose normalised forces sum to ``contact_threshold``
   (``contact``), fits the contact normal, and while ``|theta - theta_r| > tolerance`` (and at
   most ``max_corrections`` times) turns the face towards the normal, pivoting on the contact,
   backs off ``retreat_mm`` and approaches again (``correct``). The turn is
   ``gain * (theta - theta_r)``, and ``gain`` is multiplied by ``gain_decay`` whenever the
   contact swaps sides (the last turn overshot). Theta from four normalised forces measures
   where the contact is more than how far the face is tilted (a rim contact reads about 25
   degrees whatever the tilt), so a fixed gain would swing from rim to rim; halving on each
   overshoot closes in on the flush pose, while repeated turns the same way reach a steep
   face (the paper gives no controller gains).
   RG grasps at its final contact (the paper's "final stable contact"), without a further press.
5. ``grasp`` (magnet on), ``lift``, ``transfer`` to above the pad, ``release`` (magnet off):
   the instruments that end on the pad are the trial's outcome.

Both protocols see the same scene and the same pose-estimate noise (paired design); only the
force loop differs. Sensors are read at 5 Hz and every sample is a trace row.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
import pybullet as pb

from rsn.grasp import forces as fz
from rsn.grasp.instruments import SHAPES
from rsn.grasp.pose import estimate_pose
from rsn.grasp.rig import EndEffector, RigParams, axis_angle, frame_from_axis, heightmap, new_world
from rsn.grasp.scene import PAD_CENTRE, build_world, make_layout, on_pad, pile_is_standing
from rsn.grasp.traces import NORMALISED, RAW
from rsn.seeding import rng

PARK = np.array([PAD_CENTRE[0], PAD_CENTRE[1], 0.15])
VERTICAL = frame_from_axis(np.array([0.0, 0.0, 1.0]))


def sensor_gains(seed: int, spread: float) -> np.ndarray:
    """The rig's fixed per-sensor gains ``(4,)``: ``1 + U(-spread, spread)``."""
    return 1.0 + rng(seed, "grasp", "sensor-gains").uniform(-spread, spread, 4)


def calibrate(
    params: RigParams, gains: np.ndarray, seed: int, *, tilt_deg: float, press_mm: float
) -> fz.Calibration:
    """The paper's calibration, performed in the rig on a bare plate.

    Minimum: mean reading at the ready pose (face down, in the air). Maximum of sensor ``x``:
    the face tilted by `tilt_deg` so that only the rim under sensor ``x`` touches, pressed
    `press_mm` past first contact (the wrist's force cap sets the load).
    """
    client = new_world(params)
    try:
        plate = pb.createCollisionShape(
            pb.GEOM_BOX, halfExtents=[0.2, 0.2, 0.005], physicsClientId=client
        )
        pb.createMultiBody(0, plate, basePosition=[0, 0, -0.005], physicsClientId=client)
        up = np.array([0.0, 0.0, 0.05])
        effector = EndEffector(
            client, params, {}, gains, rng(seed, "grasp", "calibration"), up, VERTICAL
        )
        minimum = np.mean([effector.hold() for _ in range(3)], axis=0)
        maximum = np.zeros(4)
        # Turning about these local axes lowers the rim under up, down, left, right.
        axes = ([0, 1, 0], [0, -1, 0], [-1, 0, 0], [1, 0, 0])
        rim = params.disc_radius * np.sin(np.radians(tilt_deg))
        for k, axis in enumerate(axes):
            rotation = VERTICAL @ axis_angle(np.array(axis, float), np.radians(tilt_deg))
            effector.move(up, rotation)
            for z in np.linspace(rim + 0.01, rim - press_mm / 1000, 5):
                effector.move(np.array([0.0, 0.0, z]), rotation)
            maximum[k] = np.mean([effector.hold()[k] for _ in range(2)])
            effector.move(up, rotation)
    finally:
        pb.disconnect(client)
    return fz.Calibration(minimum, maximum)


@dataclass(frozen=True)
class TrialSpec:
    """Which trial: protocol (``"rg"``/``"olg"``), target instrument type, repetition index."""

    protocol: str
    instrument: str
    index: int

    @property
    def name(self) -> str:
        """File stem of the trial's trace, e.g. ``rg_scalpel_03``."""
        return f"{self.protocol}_{self.instrument}_{self.index:02d}"


class _Recorder:
    """Collects trace rows: one per sensor sample."""

    def __init__(self, spec: TrialSpec, calibration: fz.Calibration) -> None:
        self.spec, self.calibration = spec, calibration
        self.rows: list[dict[str, Any]] = []
        self.pose = ""

    def log(self, effector: EndEffector, phase: str, raw: np.ndarray) -> np.ndarray:
        normalised = fz.normalise(raw, self.calibration)
        theta = np.degrees(fz.contact_angle(fz.contact_normal(normalised)))
        self.rows.append(
            {
                "trial": self.spec.name,
                "protocol": self.spec.protocol,
                "instrument": self.spec.instrument,
                "pose": self.pose,
                "time_s": round(effector.time, 6),
                "phase": phase,
                **dict(zip(RAW, raw.tolist(), strict=True)),
                **dict(zip(NORMALISED, normalised.tolist(), strict=True)),
                "theta_deg": theta,
            }
        )
        return normalised


def _min_jerk(s: float) -> float:
    return 10 * s**3 - 15 * s**4 + 6 * s**5


def _travel(effector, recorder, phase, position, rotation, seconds) -> None:
    # Smooth (minimum-jerk) motion sampled per sensor period.
    ticks = max(1, int(np.ceil(seconds * effector.params.sample_hz)))
    start = effector.position.copy()
    start_rotation = effector.rotation.copy()
    relative = start_rotation.T @ rotation
    angle = np.arccos(np.clip((np.trace(relative) - 1) / 2, -1.0, 1.0))
    axis = np.array(
        [
            relative[2, 1] - relative[1, 2],
            relative[0, 2] - relative[2, 0],
            relative[1, 0] - relative[0, 1],
        ]
    )
    for k in range(1, ticks + 1):
        s = _min_jerk(k / ticks)
        turn = axis_angle(axis, s * angle) if angle > 1e-9 else np.eye(3)
        raw = effector.move(start + s * (position - start), start_rotation @ turn)
        recorder.log(effector, phase, raw)


def _approach(effector, recorder, aim, rotation, standoff, depth, speed, threshold):
    """Step along the face axis from `standoff` before `aim` to `depth` past it.

    Returns the normalised forces of the first sample over `threshold` (None: never checked or
    never reached).
    """
    axis = rotation[:, 2]
    step = speed / effector.params.sample_hz
    ticks = max(1, int(np.ceil((standoff + depth) / step)))
    for k in range(1, ticks + 1):
        offset = standoff - min(standoff + depth, k * step)
        raw = effector.move(aim + axis * offset, rotation)
        forces = recorder.log(effector, "approach", raw)
        if threshold is not None and forces.sum() >= threshold:
            recorder.rows[-1]["phase"] = "contact"
            return forces
    return None


def run_trial(
    spec: TrialSpec,
    grasp: dict[str, Any],
    seed: int,
    calibration: fz.Calibration,
    gains: np.ndarray,
    sigma_ref: float,
) -> tuple[pd.DataFrame, dict[str, Any]]:
    """Run one trial in a fresh pybullet world.

    Parameters
    ----------
    spec : TrialSpec
    grasp : dict
        The ``grasp`` config as a plain dict (``rig``, ``camera``, ``pose``, ``noise``,
        ``control``, ``standing_fraction``, ``settle_s``).
    seed : int
        The pipeline seed.
    calibration : Calibration
    gains : (4,) float
        The sensors' gains (:func:`sensor_gains`).
    sigma_ref : float
        Flat/standing threshold on ``sigma_h``.

    Returns
    -------
    trace : pandas.DataFrame
        Rows in the :mod:`rsn.grasp.traces` format.
    summary : dict
        ``n_picked``, ``picked`` (types), ``standing_true``, ``standing_estimated``,
        ``corrections``, ``sigma_h``, ``sim_time_s``.
    """
    params = RigParams.from_config(grasp["rig"])
    control = grasp["control"]
    layout = make_layout(
        spec.instrument,
        rng(seed, "grasp", "scene", spec.instrument, spec.index),
        standing_fraction=grasp["standing_fraction"],
    )
    client = new_world(params)
    try:
        bodies, _ = build_world(client, layout)
        steel = {
            body: SHAPES[placement.name].thickness
            for body, placement in zip(bodies, layout.placements, strict=True)
            if placement.pile == layout.target_pile
        }
        effector = EndEffector(
            client,
            params,
            steel,
            gains,
            rng(seed, "grasp", "sensor-noise", spec.protocol, spec.instrument, spec.index),
            PARK,
            VERTICAL,
        )
        recorder = _Recorder(spec, calibration)
        for _ in range(int(round(grasp["settle_s"] * params.sample_hz))):
            recorder.log(effector, "settle", effector.hold())
        standing_true = pile_is_standing(client, bodies, layout)
        aim, rotation, pose, standing = _plan(client, bodies, layout, grasp, seed, spec, sigma_ref)
        recorder.pose = "standing" if standing else "flat"
        for row in recorder.rows:
            row["pose"] = recorder.pose
        standoff = control["standoff_mm"] / 1000
        start = aim + rotation[:, 2] * standoff
        _travel(
            effector,
            recorder,
            "move",
            np.array([*start[:2], start[2] + 0.05]),
            rotation,
            control["move_s"],
        )
        _travel(effector, recorder, "move", start, rotation, 0.4)
        speed = control["approach_mm_s"] / 1000
        corrections = 0
        if spec.protocol == "olg":
            _approach(
                effector, recorder, aim, rotation, standoff, control["press_mm"] / 1000, speed, None
            )
        else:
            threshold = control["contact_threshold"]
            overtravel = control["overtravel_mm"] / 1000
            forces = _approach(
                effector, recorder, aim, rotation, standoff, overtravel, speed, threshold
            )
            tolerance = np.radians(control["tolerance_deg"])
            theta_r = np.radians(control["theta_r_deg"])
            gain, previous_axis = control["gain"], None
            while forces is not None and corrections < control["max_corrections"]:
                normal = fz.contact_normal(forces)
                delta = fz.contact_angle(normal) - theta_r
                if abs(delta) <= tolerance:
                    break
                turn_axis = np.cross([0.0, 0.0, 1.0], normal)
                turn_axis /= np.linalg.norm(turn_axis)
                if previous_axis is not None and turn_axis @ previous_axis < 0:
                    gain *= control["gain_decay"]  # the contact swapped sides: overshot
                previous_axis = turn_axis
                pivot, _ = effector.actual_face()
                rotation = rotation @ axis_angle(turn_axis, gain * delta)
                retreat = control["retreat_mm"] / 1000
                _travel(
                    effector, recorder, "correct", pivot + rotation[:, 2] * retreat, rotation, 0.2
                )
                corrections += 1
                forces = _approach(
                    effector, recorder, pivot, rotation, retreat, overtravel, speed, threshold
                )
        effector.magnet_on = True
        for _ in range(2):
            recorder.log(effector, "grasp", effector.hold())
        lift = effector.position + np.array([0.0, 0.0, control["lift_mm"] / 1000])
        _travel(effector, recorder, "lift", lift, effector.rotation.copy(), control["lift_s"])
        # Across at the lift height, so that what hangs from the magnet clears the other piles.
        above_pad = np.array([PAD_CENTRE[0], PAD_CENTRE[1], max(lift[2], 0.08)])
        _travel(effector, recorder, "transfer", above_pad, VERTICAL, control["transfer_s"])
        low = np.array([PAD_CENTRE[0], PAD_CENTRE[1], control["release_height_mm"] / 1000])
        _travel(effector, recorder, "transfer", low, VERTICAL, 0.6)
        effector.magnet_on = False
        for _ in range(2):
            recorder.log(effector, "release", effector.hold())
        picked = [layout.placements[i].name for i in on_pad(client, bodies)]
        sim_time = effector.time
    finally:
        pb.disconnect(client)
    trace = pd.DataFrame(recorder.rows)
    trace["n_picked"] = len(picked)
    summary = {
        "trial": spec.name,
        "protocol": spec.protocol,
        "instrument": spec.instrument,
        "n_picked": len(picked),
        "picked": picked,
        "standing_true": standing_true,
        "standing_estimated": standing,
        "corrections": corrections,
        "sigma_h": pose.sigma_h,
        "sim_time_s": sim_time,
    }
    return trace, summary


def camera_view(
    client: int, bodies: list[int], layout, camera: dict[str, Any], noise_rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, dict[str, float]]:
    """The depth camera's view of the target pile's area.

    Returns
    -------
    depth : (H, W) uint8
        ``offset + height_mm * levels_per_mm + N(0, noise)``, clipped to 1..255.
    mask : (H, W) bool
        The target pile (ground truth, standing in for the segmentation).
    geometry : dict
        Pixel-to-world mapping (:func:`rsn.grasp.rig.heightmap`).
    """
    members = [i for i, p in enumerate(layout.placements) if p.pile == layout.target_pile]
    xy = np.array([layout.placements[i].position[:2] for i in members])
    centre = tuple(xy.mean(axis=0))
    height, label, geometry = heightmap(
        client, bodies, centre=centre, size=tuple(camera["roi"]), resolution=camera["resolution"]
    )
    levels = camera["depth_offset"] + height * 1000 * camera["depth_levels_per_mm"]
    levels += noise_rng.normal(0.0, camera["depth_noise"], levels.shape)
    depth = np.clip(np.round(levels), 1, 255).astype(np.uint8)
    mask = np.isin(label, members)
    return depth, mask, geometry


def _plan(client, bodies, layout, grasp, seed, spec, sigma_ref):
    camera, pose_cfg, noise = grasp["camera"], grasp["pose"], grasp["noise"]
    noise_rng = rng(seed, "grasp", "pose-noise", spec.instrument, spec.index)
    depth, mask, geometry = camera_view(client, bodies, layout, camera, noise_rng)
    pose = estimate_pose(mask, depth, name=spec.name, **pose_cfg["hough"])
    standing = pose.standing(sigma_ref)
    resolution = geometry["resolution"]

    def world(point):
        return np.array(
            [geometry["x0"] + point[0] * resolution, geometry["y0"] - point[1] * resolution]
        )

    def height_at(point):
        col, row = np.round(point).astype(int)
        return (
            (float(depth[row, col]) - camera["depth_offset"]) / camera["depth_levels_per_mm"] / 1000
        )

    # Chord samples are 0.5 px apart, so a pixel of inset is two samples.
    inset = int(round(pose_cfg["inset_mm"] / 1000 / resolution * 2))
    target_px = pose.chord[min(inset, len(pose.chord) - 1)]
    aim = np.array([*world(target_px), max(0.0, height_at(target_px))])
    outward = world(pose.grasp_point) - world(pose.far_point)
    outward = np.array([*outward / max(np.linalg.norm(outward), 1e-9), 0.0])
    axis = np.array([0.0, 0.0, 1.0])
    if standing:
        tilt = _face_tilt_from_profile(pose, camera, resolution, pose_cfg)
        axis = np.cos(tilt) * axis + np.sin(tilt) * outward
    dominant = np.array([*pose.direction * [1, -1] * resolution, 0.0])
    rotation = frame_from_axis(axis, roll_reference=dominant)
    aim = aim + noise_rng.normal(0.0, noise["position_mm"] / 1000, 3)
    jitter = np.radians(noise["angle_deg"]) * noise_rng.normal(size=2)
    rotation = (
        rotation
        @ axis_angle(np.array([1.0, 0.0, 0.0]), jitter[0])
        @ axis_angle(np.array([0.0, 1.0, 0.0]), jitter[1])
    )
    return aim, rotation, pose, standing


def _face_tilt_from_profile(pose, camera, resolution, pose_cfg) -> float:
    # Slope of the height (mm) against distance (mm) over the profile's first window.
    distance = pose.profile_offset * resolution * 1000
    heights = (pose.profile * 255 - camera["depth_offset"]) / camera["depth_levels_per_mm"]
    window = distance <= pose_cfg["slope_window_mm"]
    if window.sum() < 3:
        return np.radians(pose_cfg["max_tilt_deg"])
    slope = np.polyfit(distance[window], heights[window], 1)[0]
    return float(np.clip(np.arctan(max(slope, 0.0)), 0.0, np.radians(pose_cfg["max_tilt_deg"])))

"""DVC stage ``grasp_sensing_bench``: does the force loop measure tilt? Known tilts, one probe each.

Surfaces: a steel plate tilted by ``bench.plate_tilts_deg`` in ``bench.azimuths`` azimuths
(approached with a vertical wrist), and each instrument type lying flat (static) on the tray,
approached with the wrist tilted by ``bench.instrument_tilts_deg`` about
``bench.instrument_azimuths`` azimuths, aimed at the middle of its shank. Each probe runs RG's
sensing as the trials do (:mod:`rsn.grasp.control.motions`): guarded approach, press, the servo that
turns the wrist about the contact until the force plane is level. The rig's tilt estimate is
the angle between the wrist's axis before the servo and the surface normal the loop ends on
(the final wrist turned by the remaining force-plane estimate).

Output ``paths.grasp_sensing_bench``: one row per probe, columns ``surface, true_tilt_deg,
azimuth_deg, estimated_tilt_deg`` (and ``aligned_deg``: the final wrist-to-surface angle).
Each probe is kept in ``paths.grasp_memo_sensing_bench`` (:mod:`rsn.memo`), so a killed bench
resumes with the probes it had finished.
"""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
import pybullet as pb
from joblib import Parallel, delayed
from omegaconf import DictConfig, OmegaConf

from rsn.grasp.control import forces as fz
from rsn.grasp.control.motions import Gains, Logger, servo_flush
from rsn.grasp.control.sensor_calibration import (
    add_plate,
    calibrated_sensors,
    probe,
    sensor_gains,
)
from rsn.grasp.sim.end_effector import EndEffector
from rsn.grasp.sim.geometry import VERTICAL, angle_between, axis_angle
from rsn.grasp.sim.instruments import SHAPES, TYPES
from rsn.grasp.sim.piles import instrument_shape
from rsn.grasp.sim.world import RigParams, rig_world
from rsn.io import atomic_path
from rsn.memo import Memo
from rsn.seeding import rng

log = logging.getLogger("rsn")
# Installed distributions whose versions are part of a probe's memo key.
PACKAGES = ("numpy", "pybullet")

COLUMNS = ("surface", "true_tilt_deg", "azimuth_deg", "estimated_tilt_deg", "aligned_deg")


def _tilted(azimuth_deg: float, tilt_deg: float) -> np.ndarray:
    azimuth = np.radians(azimuth_deg)
    return axis_angle(np.array([-np.sin(azimuth), np.cos(azimuth), 0.0]), np.radians(tilt_deg))


def measure(effector, calibration, gains: Gains, aim, rotation) -> tuple[np.ndarray, np.ndarray]:
    """Probe at `aim` from frame `rotation`, servo flush; estimated normal and final wrist axis."""
    _, tare = probe(effector, calibration, gains, aim, rotation)
    if tare is not None:  # no touch, nothing to level
        servo_flush(effector, Logger(effector, calibration, {}), calibration, gains, tare=tare)
    loads = effector.step(effector.params.steps_per_read * 4)
    tilt, axis = fz.face_tilt(
        fz.normalise(effector.read(loads), calibration), calibration.tilt_gain
    )
    normal = (effector.rotation @ axis_angle(axis, tilt))[:, 2]
    return normal, effector.rotation[:, 2]


def _probe_case(case: dict, grasp: dict, seed: int, calibration) -> dict:
    params = RigParams.from_config(grasp["rig"])
    gains = Gains.from_config(grasp["control"])
    gain = sensor_gains(seed, params.sensor_gain_spread)
    noise = rng(seed, "grasp", "bench", case["surface"], case["true_tilt_deg"], case["azimuth_deg"])
    with rig_world(params) as (client, _):
        if case["surface"] == "plate":
            surface = _tilted(case["azimuth_deg"], case["true_tilt_deg"])[:, 2]
            add_plate(client, surface)
            start, aim = VERTICAL, np.zeros(3)
        else:
            shape = SHAPES[case["surface"]]
            body = pb.createMultiBody(
                0, instrument_shape(client, case["surface"]), physicsClientId=client
            )
            pb.resetBasePositionAndOrientation(
                body, [0, 0, shape.thickness / 2], [0, 0, 0, 1], physicsClientId=client
            )
            surface = np.array([0.0, 0.0, 1.0])
            start = _tilted(case["azimuth_deg"], case["true_tilt_deg"])
            aim = np.array([*_shank_centre(case["surface"]), shape.thickness])
        effector = EndEffector(client, params, {}, gain, noise, aim + start[:, 2] * 0.02, start)
        effector.step(params.steps_per_read * 12)
        normal, wrist = measure(effector, calibration, gains, aim, start)
    return {
        **case,
        "estimated_tilt_deg": float(np.degrees(angle_between(start[:, 2], normal))),
        "aligned_deg": float(np.degrees(angle_between(wrist, surface))),
    }


def _shank_centre(name: str) -> tuple[float, float]:
    # The middle of the instrument's longest box (its shank or handle), in its frame.
    x, y, _, _ = max(SHAPES[name].boxes, key=lambda box: box[2])
    return x, y


def bench_cases(bench: dict) -> list[dict]:
    """Every probe of the bench: surface x tilt x azimuth."""
    plate = [
        {"surface": "plate", "true_tilt_deg": float(t), "azimuth_deg": float(a)}
        for t in bench["plate_tilts_deg"]
        for a in np.arange(bench["azimuths"]) * 360.0 / bench["azimuths"]
    ]
    tools = [
        {"surface": name, "true_tilt_deg": float(t), "azimuth_deg": float(a)}
        for name in TYPES
        for t in bench["instrument_tilts_deg"]
        for a in bench["instrument_azimuths"]
    ]
    return plate + tools


def run_bench(
    grasp: dict, seed: int, jobs: int, calibration, memo: str | None = None
) -> tuple[pd.DataFrame, dict[str, int]]:
    """Run every bench probe (joblib over `jobs` workers); one row per probe.

    With `memo` (a folder, :mod:`rsn.memo`), each probe is kept there, keyed by the probe, the
    ``grasp`` settings but the bench's list of probes, the seed, the calibration and the code,
    and read back on a rerun. Returns the table and the memo's counts (empty without `memo`).
    """
    # The bench's probe list says which probes there are, not how one runs: not in its key.
    probe_grasp = {key: value for key, value in grasp.items() if key != "bench"}
    cases = bench_cases(grasp["bench"])
    if memo is None:
        rows = Parallel(n_jobs=jobs)(
            delayed(_probe_case)(case, probe_grasp, seed, calibration) for case in cases
        )
        return pd.DataFrame(rows, columns=list(COLUMNS)), {}
    store = Memo(memo, _probe_case, packages=PACKAGES)
    outcomes = Parallel(n_jobs=jobs)(
        delayed(store)(case=case, grasp=probe_grasp, seed=seed, calibration=calibration)
        for case in cases
    )
    counts = store.report(outcomes, log, "probes")
    return pd.DataFrame([o.value for o in outcomes], columns=list(COLUMNS)), counts


def summarise(table: pd.DataFrame, *, max_tilt_deg: float) -> dict:
    """Median and p90 absolute error and the correlation over probes at tilts <= `max_tilt_deg`."""
    if table.empty:
        raise ValueError("sensing bench: no probes")
    within = table[table["true_tilt_deg"] <= max_tilt_deg]
    error = (within["estimated_tilt_deg"] - within["true_tilt_deg"]).abs()
    return {
        "tilt_error_median_deg": float(error.median()),
        "tilt_error_p90_deg": float(error.quantile(0.9)),
        "tilt_correlation": float(
            np.corrcoef(within["true_tilt_deg"], within["estimated_tilt_deg"])[0, 1]
        ),
        "aligned_median_deg": float(within["aligned_deg"].median()),
        "probes": int(len(within)),
    }


def run(cfg: DictConfig) -> dict:
    """Stage entry: calibrate, run the bench, write ``paths.grasp_sensing_bench``."""
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    seed = int(cfg.seed)
    _, calibration = calibrated_sensors(grasp, seed)
    table, counts = run_bench(
        grasp, seed, int(cfg.jobs), calibration, memo=cfg.paths.grasp_memo_sensing_bench
    )
    with atomic_path(cfg.paths.grasp_sensing_bench) as tmp:
        table.to_csv(tmp, index=False, float_format="%.4f")
    return {"metrics": summarise(table, max_tilt_deg=grasp["bench"]["goal_max_tilt_deg"]) | counts}

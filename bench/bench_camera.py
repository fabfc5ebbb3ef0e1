"""The depth camera's cost: one view under the kinect image formation against the ideal one,
and against a whole trial (the ceiling: the camera model adds <= 10 % to a trial).

Baseline: one OLG trial of a settled powered-study scene (``run_scene``), in the same run.
Run: ``python bench/bench_camera.py [--views 40]``.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import asdict

import numpy as np
import pybullet as pb
from hydra import compose, initialize_config_dir
from omegaconf import OmegaConf

from rsn.grasp.control.motions import Gains
from rsn.grasp.control.sensor_calibration import calibrate, sensor_gains
from rsn.grasp.perception.camera import camera_view
from rsn.grasp.perception.depth_model import KinectParams
from rsn.grasp.sim.world import RigParams, new_world
from rsn.grasp.studies.paired_scene import SceneSpec, _layout, run_scene
from rsn.pipeline.config import CONF_DIR

# The kinect camera of the committed fit, rounded (the cost does not depend on the values).
KINECT = KinectParams(1.0, -3.35, 1.5, 1.8, 2.6, 0.48, 0.016, 0.0, 3, 95)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--views", type=int, default=40)
    args = parser.parse_args()
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        grasp = OmegaConf.to_container(compose(config_name="config").grasp, resolve=True)
    grasp["camera"]["kinect"] = asdict(KINECT)
    params = RigParams.from_config(grasp["rig"])
    spec = SceneSpec("powered", "scissors", 0, 0)
    client = new_world(params)
    layout, bodies = _layout(client, spec, grasp, 0)
    for _ in range(120):
        pb.stepSimulation(physicsClientId=client)
    members = [i for i, p in enumerate(layout.placements) if p.pile == layout.target_pile]
    times = {}
    for model in ("ideal", "kinect", "ideal", "kinect"):  # alternated: load drifts cancel
        camera = {**grasp["camera"], "model": model}
        start = time.process_time()
        for k in range(args.views):
            camera_view(client, bodies, members, camera, np.random.default_rng(k))
        times.setdefault(model, []).append((time.process_time() - start) / args.views)
    pb.disconnect(client)
    gains = sensor_gains(0, params.sensor_gain_spread)
    calibration = calibrate(
        params, Gains.from_config(grasp["control"]), gains, 0, **grasp["calibration"]
    )
    start = time.process_time()
    run_scene(
        spec,
        ["olg"],
        {**grasp, "camera": {**grasp["camera"], "model": "ideal"}},
        0,
        calibration,
        gains,
        0.0082,
    )
    trial = time.process_time() - start
    ideal, kinect = min(times["ideal"]), min(times["kinect"])
    print(f"view, ideal camera:  {1000 * ideal:.1f} ms CPU")
    print(f"view, kinect camera: {1000 * kinect:.1f} ms CPU ({kinect / ideal:.2f} x ideal)")
    print(f"one OLG trial (the baseline): {1000 * trial:.0f} ms CPU")
    print(f"the kinect model adds {100 * (kinect - ideal) / trial:.2f} % to a trial")


if __name__ == "__main__":
    main()

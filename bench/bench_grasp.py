"""Speed of the grasping rig: CPU seconds per scene against the bare physics of its world.

Baseline (same run, one core): the settled scene's world with every pile dynamic, stepped
with ``stepSimulation`` alone (no end effector, sensors, magnet or camera), in CPU seconds per
step. Measured: scenes of the powered study (settle, camera, OLG and RG trials in fresh
worlds), one core, in CPU seconds per scene and in baseline steps per scene; and the
projection of the full profile's grasp stages (validation scenes, bench probes, scenes) onto
``cfg.jobs`` cores. CPU time (``time.process_time``), not wall time: the machine is shared.
Uses sigma_ref from ``reports/grasp/sigma.json`` when present (else 0.0075; speed barely
depends on it). ``--scenes N`` scenes per type (default 1).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import pybullet as pb
from omegaconf import OmegaConf

from rsn.grasp.analysis.sigma_ref import read_sigma_ref
from rsn.grasp.control.motions import Gains
from rsn.grasp.control.sensor_calibration import calibrate, sensor_gains
from rsn.grasp.grasp_sensing_bench import bench_cases
from rsn.grasp.grasp_simulate import scene_specs
from rsn.grasp.sim.instruments import TYPES
from rsn.grasp.sim.piles import build_world, make_layout
from rsn.grasp.sim.world import RigParams, new_world
from rsn.grasp.studies.paired_scene import SceneSpec, run_scene
from rsn.seeding import rng

ROOT = Path(__file__).resolve().parents[1]


def _bare_step(grasp: dict, seed: int, steps: int = 480) -> float:
    """CPU seconds per physics step of a whole scene, every pile dynamic."""
    params = RigParams.from_config(grasp["rig"])
    layout = make_layout("hemostat", rng(seed, "bench"), standing_fraction=0.4)
    client = new_world(params)
    try:
        build_world(client, layout)
        start = time.process_time()
        for _ in range(steps):
            pb.stepSimulation(physicsClientId=client)
        return (time.process_time() - start) / steps
    finally:
        pb.disconnect(client)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=1, help="scenes per instrument type")
    args = parser.parse_args()
    cfg = OmegaConf.load(ROOT / "params.yaml")
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    seed = int(cfg.seed)
    sigma_path = ROOT / cfg.paths.grasp_sigma
    sigma_ref = read_sigma_ref(sigma_path) if sigma_path.is_file() else 0.0075
    params = RigParams.from_config(grasp["rig"])
    gains = sensor_gains(seed, params.sensor_gain_spread)
    calibration = calibrate(
        params, Gains.from_config(grasp["control"]), gains, seed, **grasp["calibration"]
    )
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    bare = _bare_step(grasp, seed)
    print(
        f"baseline: one physics step of a whole scene, every pile dynamic: {bare * 1e3:.2f} ms CPU"
    )
    protocols = grasp["protocols"]
    start, simulated = time.process_time(), 0.0
    specs = [SceneSpec("powered", name, k, 0) for name in TYPES for k in range(args.scenes)]
    for spec in specs:
        for _, summary in run_scene(spec, protocols, grasp, seed, calibration, gains, sigma_ref):
            simulated += summary["duration_s"]
    per_scene = (time.process_time() - start) / len(specs)
    print(
        f"scene (settle, camera, {len(protocols)} trials), one core: {per_scene:.2f} s CPU = "
        f"{per_scene / bare:.0f} baseline steps; {simulated / len(specs):.1f} s simulated"
    )
    scenes = len(scene_specs(grasp))
    probes = len(bench_cases(grasp["bench"]))
    jobs = int(cfg.jobs)
    print(
        f"full profile: {scenes} scenes, {probes} bench probes, "
        f"{grasp['validation']['scenes']} validation scenes; scenes alone "
        f"{scenes * per_scene:.0f} s CPU = {scenes * per_scene / jobs:.0f} s on {jobs} cores"
    )


if __name__ == "__main__":
    main()

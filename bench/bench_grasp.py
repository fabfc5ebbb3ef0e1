"""Speed of the grasping rig: simulated seconds per wall second, and the 100 trials' wall time.

Baseline (same run, one core): the bare physics of a trial's world, i.e. the settled scene
stepped with ``stepSimulation`` alone (no end effector, sensors, magnet or camera). Measured:

* one OLG and one RG trial, one core: simulated seconds per wall second, and the ratio of the
  bare physics' speed to it (what the rig's instrumentation costs);
* the whole experiment (``grasp.trials_per_instrument`` x 5 types x 2 protocols; 100 with the
  paper's config) on ``grasp.n_jobs`` processes, as grasp_simulate runs it: wall time,
  simulated s per wall s. Pass ``--trials N`` to run N per type and protocol instead.

Uses sigma_ref from ``reports/grasp/sigma.json`` when present (else 0.009; speed barely
depends on it).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import pybullet as pb
from joblib import Parallel, delayed
from omegaconf import OmegaConf

from rsn.grasp.protocol import TrialSpec, calibrate, run_trial, sensor_gains
from rsn.grasp.rig import RigParams, new_world
from rsn.grasp.scene import build_world, make_layout
from rsn.grasp.simulate import read_sigma_ref, trial_specs
from rsn.seeding import rng

ROOT = Path(__file__).resolve().parents[1]


def _bare_physics(grasp: dict, seed: int, seconds: float) -> float:
    """Simulated seconds per wall second of a trial's world stepped alone."""
    params = RigParams.from_config(grasp["rig"])
    layout = make_layout(
        "hemostat", rng(seed, "grasp", "scene", "hemostat", 0), standing_fraction=0.4
    )
    client = new_world(params)
    try:
        build_world(client, layout)
        steps = int(seconds / params.time_step)
        start = time.perf_counter()
        for _ in range(steps):
            pb.stepSimulation(physicsClientId=client)
        wall = time.perf_counter() - start
    finally:
        pb.disconnect(client)
    return steps * params.time_step / wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--trials", type=int, default=None, help="trials per type and protocol")
    args = parser.parse_args()
    cfg = OmegaConf.load(ROOT / "params.yaml")
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    seed = int(cfg.seed)
    sigma_path = ROOT / cfg.paths.grasp_sigma
    sigma_ref = read_sigma_ref(sigma_path) if sigma_path.is_file() else 0.009
    params = RigParams.from_config(grasp["rig"])
    gains = sensor_gains(seed, params.sensor_gain_spread)
    calibration = calibrate(params, gains, seed, **grasp["calibration"])
    load = os.getloadavg()[0]
    print(f"machine: {os.cpu_count()} cores, load average {load:.1f}")

    single = []
    for protocol in ("olg", "rg"):
        start = time.perf_counter()
        _, summary = run_trial(
            TrialSpec(protocol, "hemostat", 0), grasp, seed, calibration, gains, sigma_ref
        )
        wall = time.perf_counter() - start
        single.append((protocol, summary["sim_time_s"], wall))
    bare = _bare_physics(grasp, seed, seconds=4.0)
    print(f"baseline: bare physics of a trial's world, one core: {bare:.2f} simulated s per wall s")
    for protocol, simulated, wall in single:
        speed = simulated / wall
        print(
            f"{protocol} trial, one core: {simulated:.1f} s simulated in {wall:.2f} s wall = "
            f"{speed:.2f} simulated s per wall s ({bare / speed:.2f} x slower than bare physics)"
        )

    per_type = args.trials or int(grasp["trials_per_instrument"])
    specs = trial_specs(grasp["protocols"], per_type)
    start = time.perf_counter()
    results = Parallel(n_jobs=grasp["n_jobs"])(
        delayed(run_trial)(spec, grasp, seed, calibration, gains, sigma_ref) for spec in specs
    )
    wall = time.perf_counter() - start
    simulated = sum(summary["sim_time_s"] for _, summary in results)
    print(
        f"experiment: {len(specs)} trials on {grasp['n_jobs']} processes in {wall:.1f} s wall "
        f"({simulated:.0f} s simulated, {simulated / wall:.2f} simulated s per wall s; "
        f"goal for 100 trials: < 180 s)"
    )


if __name__ == "__main__":
    main()

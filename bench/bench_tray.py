"""Speed of the tray study and of the rig's result-preserving speed-ups, as ratios in one run.

1. The rig, old against new: the smoke profile's grasp_simulate scenes (settle, camera, OLG,
   RG and ARG trials) run in child processes on a baseline commit's ``src/`` and ``conf/``
   (``--baseline``, ``git archive``) and on this checkout, alternately (``--rounds`` of each,
   so both see the same load), in CPU seconds: all of it, the rig loop (``EndEffector.follow``
   and ``step``) and pybullet's ``stepSimulation`` within it. Each child also prints a digest
   of every trial row and trace (floats at 17 digits): equal digests mean the speed-up changed
   no result.
2. The tray: one tray cleared under RG for ``--attempts`` attempts (0: skip), in CPU seconds
   per attempt and in baseline steps (one physics step of the settled tray with every
   instrument dynamic, measured in the same run).

CPU time (``time.process_time``), not wall time: the machine is shared. The rsn imports sit in
the functions: a child imports the baseline's sources, which have no tray modules. Uses sigma_ref
0.0082 (speed barely depends on it).
"""

from __future__ import annotations

import argparse
import hashlib
import os
import pickle
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIGMA_REF = 0.0082


def _grasp_config(overrides: list[str]):
    from hydra import compose, initialize_config_dir
    from omegaconf import OmegaConf

    from rsn.config import CONF_DIR

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=overrides)
    return OmegaConf.to_container(cfg.grasp, resolve=True), int(cfg.seed)


def _calibrated(grasp: dict, seed: int):
    from rsn.grasp.calibration import calibrate, sensor_gains
    from rsn.grasp.control import Gains
    from rsn.grasp.rig import RigParams

    params = RigParams.from_config(grasp["rig"])
    gains = sensor_gains(seed, params.sensor_gain_spread)
    control = Gains.from_config(grasp["control"])
    return gains, calibrate(params, control, gains, seed, **grasp["calibration"])


def _timed(function, spent: list[float], depth: list[int]):
    # `function` with its CPU time added to spent[0] (outermost calls only: follow calls step).
    def timed(*args, **kwargs):
        depth[0] += 1
        start = time.process_time()
        try:
            return function(*args, **kwargs)
        finally:
            depth[0] -= 1
            if depth[0] == 0:
                spent[0] += time.process_time() - start

    return timed


def child() -> None:
    """Run the smoke profile's scenes; print CPU seconds (all, the rig loop, pybullet's
    ``stepSimulation`` in it) and the digest of every result."""
    import pybullet as pb

    from rsn.grasp.protocol import run_scene
    from rsn.grasp.rig import EndEffector
    from rsn.grasp.simulate import scene_specs

    rig, physics = [0.0], [0.0]
    rig_depth, physics_depth = [0], [0]
    EndEffector.follow = _timed(EndEffector.follow, rig, rig_depth)
    EndEffector.step = _timed(EndEffector.step, rig, rig_depth)
    pb.stepSimulation = _timed(pb.stepSimulation, physics, physics_depth)
    grasp, seed = _grasp_config(["profile=smoke"])
    gains, calibration = _calibrated(grasp, seed)
    start, results = time.process_time(), []
    rig[0] = physics[0] = 0.0
    for spec in scene_specs(grasp):
        for trace, summary in run_scene(
            spec, grasp["protocols"], grasp, seed, calibration, gains, SIGMA_REF
        ):
            results.append((trace.to_csv(index=False, float_format="%.17g"), summary))
    cpu = time.process_time() - start
    digest = hashlib.sha256(pickle.dumps(results)).hexdigest()[:16]
    print(f"{cpu:.3f} {rig[0]:.3f} {physics[0]:.3f} {digest}")


def _run_child(source: Path) -> tuple[float, float, float, str]:
    env = {**os.environ, "PYTHONPATH": str(source)}
    out = subprocess.run(
        [sys.executable, __file__, "--child"], env=env, check=True, capture_output=True, text=True
    ).stdout.split()
    return float(out[-4]), float(out[-3]), float(out[-2]), out[-1]


def _tray_cost(attempts: int) -> tuple[float, float, int]:
    import pybullet as pb

    from rsn.grasp.rig import RigParams, new_world
    from rsn.grasp.scene import build_world
    from rsn.grasp.tray_clear import clear_tray
    from rsn.grasp.tray_scene import settled_tray

    grasp, seed = _grasp_config([f"grasp.tray.attempts_per_instrument={attempts / 31}"])
    gains, calibration = _calibrated(grasp, seed)
    params = RigParams.from_config(grasp["rig"])
    client = new_world(params)
    try:
        tray = settled_tray(client, 0, seed, standing_fraction=0.4, settle_steps=120)
    finally:
        pb.disconnect(client)
    client = new_world(params)
    try:
        build_world(client, tray.layout, poses=tray.poses)
        start = time.process_time()
        for _ in range(480):
            pb.stepSimulation(physicsClientId=client)
        bare = (time.process_time() - start) / 480
    finally:
        pb.disconnect(client)
    start = time.process_time()
    rows, _ = clear_tray(tray, "rg", grasp, seed, calibration, gains, SIGMA_REF)
    per_attempt = (time.process_time() - start) / len(rows)
    return bare, per_attempt, len(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--baseline", default="5166e9c", help="commit of the old rig")
    parser.add_argument("--rounds", type=int, default=2, help="old/new runs of each")
    parser.add_argument("--attempts", type=int, default=6, help="tray attempts timed")
    args = parser.parse_args()
    if args.child:
        child()
        return
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    with tempfile.TemporaryDirectory() as folder:
        archive = Path(folder) / "baseline.tar"
        with archive.open("wb") as out:
            subprocess.run(
                ["git", "-C", str(ROOT), "archive", args.baseline, "src", "conf"],
                stdout=out,
                check=True,
            )
        with tarfile.open(archive) as tar:
            tar.extractall(folder, filter="data")
        old_source, new_source = Path(folder) / "src", ROOT / "src"
        old, new = [], []
        for _ in range(args.rounds):
            old.append(_run_child(old_source))
            new.append(_run_child(new_source))
    same = len({run[-1] for run in old + new}) == 1
    print(f"rig, smoke grasp_simulate scenes, CPU s, best of {args.rounds} (old / new):")
    for name, column in (("all", 0), ("rig loop", 1), ("its stepSimulation", 2)):
        old_cpu, new_cpu = min(run[column] for run in old), min(run[column] for run in new)
        print(f"  {name}: {old_cpu:.2f} / {new_cpu:.2f} = {old_cpu / new_cpu:.2f} x")
    python_old = min(run[1] - run[2] for run in old)
    python_new = min(run[1] - run[2] for run in new)
    print(
        f"  rig loop without stepSimulation: {python_old:.2f} / {python_new:.2f} = "
        f"{python_old / python_new:.2f} x"
    )
    print(f"  results {'identical' if same else 'DIFFER'} (digest {old[0][-1]} / {new[0][-1]})")
    if args.attempts <= 0:
        return
    bare, per_attempt, attempts = _tray_cost(args.attempts)
    print(
        f"baseline: one physics step of the settled tray, every instrument dynamic: "
        f"{bare * 1e3:.2f} ms CPU"
    )
    print(
        f"tray, RG, {attempts} attempts: {per_attempt:.2f} s CPU per attempt = "
        f"{per_attempt / bare:.0f} baseline steps; load average {os.getloadavg()[0]:.1f}"
    )


if __name__ == "__main__":
    main()

"""Speed of the tray study and of the rig's result-preserving speed-ups, as ratios in one run.

1. The rig, old against new: the smoke profile's grasp_simulate scenes (settle, camera, OLG and
   RG trials) run in child processes on a baseline commit's ``src/`` and ``conf/``
   (``--baseline``, ``git archive``) and on this checkout, alternately (``--rounds`` of each,
   so both see the same load), in CPU seconds. Each child also prints a digest of every trial
   row and trace (floats at 17 digits): equal digests mean the speed-up changed no result.
2. The tray: one tray cleared under RG for ``--attempts`` attempts, in CPU seconds per attempt
   and in baseline steps (one physics step of the settled tray with every instrument dynamic,
   measured in the same run).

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


def child() -> None:
    """Run the smoke profile's scenes; print CPU seconds and the digest of every result."""
    from rsn.grasp.protocol import run_scene
    from rsn.grasp.simulate import scene_specs

    grasp, seed = _grasp_config(["profile=smoke"])
    gains, calibration = _calibrated(grasp, seed)
    start, results = time.process_time(), []
    for spec in scene_specs(grasp):
        for trace, summary in run_scene(
            spec, grasp["protocols"], grasp, seed, calibration, gains, SIGMA_REF
        ):
            results.append((trace.to_csv(index=False, float_format="%.17g"), summary))
    cpu = time.process_time() - start
    print(f"{cpu:.3f} {hashlib.sha256(pickle.dumps(results)).hexdigest()[:16]}")


def _run_child(source: Path) -> tuple[float, str]:
    env = {**os.environ, "PYTHONPATH": str(source)}
    out = subprocess.run(
        [sys.executable, __file__, "--child"], env=env, check=True, capture_output=True, text=True
    ).stdout.split()
    return float(out[-2]), out[-1]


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
    parser.add_argument("--baseline", default="e0b04f8", help="commit of the old rig")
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
    same = len({digest for _, digest in old + new}) == 1
    old_cpu, new_cpu = min(c for c, _ in old), min(c for c, _ in new)
    print(
        f"rig, smoke grasp_simulate scenes: {args.baseline} {old_cpu:.2f} s CPU, this checkout "
        f"{new_cpu:.2f} s CPU (best of {args.rounds}): {old_cpu / new_cpu:.2f} x; results "
        f"{'identical' if same else 'DIFFER'} (digest {old[0][1]} / {new[0][1]})"
    )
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

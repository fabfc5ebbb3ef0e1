"""Speed of the tray study and of the rig's result-preserving speed-ups, as ratios in one run.

1. The rig, old against new: the smoke profile's grasp_simulate scenes (settle, camera, OLG,
   RG and ARG trials) run in child processes on a baseline commit's ``src/`` and ``conf/``
   (``--baseline``, ``git archive``) and on this checkout, alternately (``--rounds`` of each,
   so both see the same load), in CPU seconds: all of it, the rig loop (``EndEffector.follow``
   and ``step``) and pybullet's ``stepSimulation`` within it. Each child also prints a digest
   of every trial row and trace (floats at 17 digits): equal digests mean the speed-up changed
   no result.
2. The tray, old against new in the same way: one tray cleared under RG for ``--attempts``
   attempts (0: skip), in CPU seconds per attempt, with the digest of its attempt rows; and
   per attempt in baseline steps (one physics step of the settled tray with every instrument
   dynamic, measured in the same run).

CPU time (``time.process_time``), not wall time: the machine is shared. The rsn imports sit in
the functions: a child imports the baseline's sources. Uses sigma_ref 0.0082 (speed barely
depends on it).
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

    from rsn.pipeline.config import CONF_DIR

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=overrides)
    return OmegaConf.to_container(cfg.grasp, resolve=True), int(cfg.seed)


def _calibrated(grasp: dict, seed: int):
    from rsn.grasp.control.motions import Gains
    from rsn.grasp.control.sensor_calibration import calibrate, sensor_gains
    from rsn.grasp.sim.world import RigParams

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


def child(kind: str, attempts: int) -> None:
    """Run the smoke profile's scenes (`kind` "scenes") or one tray under RG ("tray"); print
    CPU seconds (all, the rig loop, pybullet's ``stepSimulation`` in it), the results' count
    and the digest of every result."""
    import pybullet as pb

    from rsn.grasp.sim.end_effector import EndEffector

    rig, physics = [0.0], [0.0]
    rig_depth, physics_depth = [0], [0]
    EndEffector.follow = _timed(EndEffector.follow, rig, rig_depth)
    EndEffector.step = _timed(EndEffector.step, rig, rig_depth)
    pb.stepSimulation = _timed(pb.stepSimulation, physics, physics_depth)
    start = time.process_time()
    results = _scenes() if kind == "scenes" else _tray(attempts)
    cpu = time.process_time() - start
    digest = hashlib.sha256(pickle.dumps(results)).hexdigest()[:16]
    print(f"{cpu:.3f} {rig[0]:.3f} {physics[0]:.3f} {len(results)} {digest}")


def _scenes() -> list:
    from rsn.grasp.grasp_simulate import scene_specs
    from rsn.grasp.studies.paired_scene import run_scene

    grasp, seed = _grasp_config(["profile=smoke"])
    gains, calibration = _calibrated(grasp, seed)
    results = []
    for spec in scene_specs(grasp):
        for trace, summary in run_scene(
            spec, grasp["protocols"], grasp, seed, calibration, gains, SIGMA_REF
        ):
            results.append((trace.to_csv(index=False, float_format="%.17g"), summary))
    return results


def _tray_setup(attempts: int):
    import pybullet as pb

    from rsn.grasp.sim.full_tray import settled_tray
    from rsn.grasp.sim.world import RigParams, new_world

    grasp, seed = _grasp_config([f"grasp.tray.attempts_per_instrument={attempts / 31}"])
    params = RigParams.from_config(grasp["rig"])
    client = new_world(params)
    try:
        tray = settled_tray(client, 0, seed, standing_fraction=0.4, settle_steps=120)
    finally:
        pb.disconnect(client)
    return grasp, seed, params, tray


def _tray(attempts: int) -> list:
    from rsn.grasp.studies.tray_clearing import clear_tray

    grasp, seed, _, tray = _tray_setup(attempts)
    gains, calibration = _calibrated(grasp, seed)
    rows, _ = clear_tray(tray, "rg", grasp, seed, calibration, gains, SIGMA_REF)
    return rows


def _run_child(source: Path, kind: str, attempts: int) -> tuple[float, float, float, int, str]:
    env = {**os.environ, "PYTHONPATH": str(source)}
    out = subprocess.run(
        [sys.executable, __file__, "--child", kind, "--attempts", str(attempts)],
        env=env,
        check=True,
        capture_output=True,
        text=True,
    ).stdout.split()
    return float(out[-5]), float(out[-4]), float(out[-3]), int(out[-2]), out[-1]


def _bare_step(attempts: int) -> float:
    # CPU seconds of one physics step of the settled tray, every instrument dynamic.
    import pybullet as pb

    from rsn.grasp.sim.piles import build_world
    from rsn.grasp.sim.world import new_world

    _, _, params, tray = _tray_setup(attempts)
    client = new_world(params)
    try:
        build_world(client, tray.layout, poses=tray.poses)
        start = time.process_time()
        for _ in range(480):
            pb.stepSimulation(physicsClientId=client)
        return (time.process_time() - start) / 480
    finally:
        pb.disconnect(client)


def _compare(label: str, old: list, new: list, *, per_result: bool) -> None:
    # The fastest run of each side (CPU per tray attempt with `per_result`), old against new,
    # also in units of the same run's stepSimulation time (the same code on both sides, so a
    # measure of the load the run saw); and whether every digest agrees.
    divisor = new[0][3] if per_result else 1
    (old_all, old_rig, old_physics, *_), (new_all, new_rig, new_physics, *_) = (
        min(runs, key=lambda run: run[0]) for runs in (old, new)
    )
    unit = " per attempt" if per_result else ""
    print(f"{label}, CPU s{unit}, fastest of {len(old)} (old / new):")
    for name, before, after in (
        ("all", old_all, new_all),
        ("rig loop", old_rig, new_rig),
        ("its stepSimulation", old_physics, new_physics),
        ("rig loop without stepSimulation", old_rig - old_physics, new_rig - new_physics),
    ):
        print(f"  {name}: {before / divisor:.3f} / {after / divisor:.3f} = {before / after:.2f} x")
    for name, before, after in (
        ("rig loop", old_rig / old_physics, new_rig / new_physics),
        ("without it", old_rig / old_physics - 1, new_rig / new_physics - 1),
    ):
        print(
            f"  {name}, in its stepSimulation times: {before:.2f} / {after:.2f} = "
            f"{before / after:.2f} x"
        )
    same = len({run[-1] for run in old + new}) == 1
    print(f"  results {'identical' if same else 'DIFFER'} (digest {old[0][-1]} / {new[0][-1]})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--child", choices=["scenes", "tray"], help=argparse.SUPPRESS)
    parser.add_argument("--baseline", default="5166e9c", help="commit of the old rig")
    parser.add_argument("--rounds", type=int, default=2, help="old/new runs of each")
    parser.add_argument("--attempts", type=int, default=6, help="tray attempts timed (0: none)")
    args = parser.parse_args()
    if args.child:
        child(args.child, args.attempts)
        return
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}")
    kinds = ["scenes"] + (["tray"] if args.attempts > 0 else [])
    runs: dict[str, tuple[list, list]] = {kind: ([], []) for kind in kinds}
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
        for _ in range(args.rounds):
            for kind, (old, new) in runs.items():
                old.append(_run_child(old_source, kind, args.attempts))
                new.append(_run_child(new_source, kind, args.attempts))
    _compare("rig, smoke grasp_simulate scenes", *runs["scenes"], per_result=False)
    if "tray" in runs:
        _compare(f"tray, RG, {runs['tray'][1][0][3]} attempts", *runs["tray"], per_result=True)
        bare = _bare_step(args.attempts)
        per_attempt = min(run[0] for run in runs["tray"][1]) / runs["tray"][1][0][3]
        print(
            f"baseline: one physics step of the settled tray, every instrument dynamic: "
            f"{bare * 1e3:.2f} ms CPU; an attempt (new) = {per_attempt / bare:.0f} baseline steps"
        )
    print(f"load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()

"""What resuming a killed study costs (rsn.memo), as ratios against a full run in one run.

The study: the smoke profile's grasp_simulate on ``--scenes`` scenes per type (five types,
``--protocols``; the sensitivity study at its zero level only, so every scene is a powered
one), run through the stage wrapper (:func:`rsn.pipeline.cli.execute`) with one worker, every
output in a temporary folder. Three runs, one after the other:

1. **full**: the memo empty (every scene computed and stored);
2. **resumed**: every other memo entry deleted first, as a run killed halfway leaves it (half
   the scenes computed, the other half read back);
3. **read back**: nothing deleted (every scene read back).

Each run's outputs (the memo left out) are digested: all three must be equal. Reported: CPU and
wall seconds of each run, the ratios to the full run, the memo's size, and the resumed run's
excess over half the full run's scene time (what reading the memo and the fixed costs add).
CPU time (``time.process_time``, one worker: the scenes run in this process), not wall time:
the machine is shared.
"""

from __future__ import annotations

import argparse
import hashlib
import logging
import shutil
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _digests(root: Path) -> str:
    digest = hashlib.sha256()
    for folder in ("data", "reports"):
        for path in sorted((root / folder).rglob("*")):
            if path.is_file() and "memo" not in path.parts:
                digest.update(str(path.relative_to(root)).encode() + path.read_bytes())
    return digest.hexdigest()


def _run(root: Path, overrides: list[str]) -> tuple[float, float, dict]:
    from hydra import compose, initialize_config_dir

    from rsn.grasp import grasp_simulate
    from rsn.pipeline.cli import execute
    from rsn.pipeline.config import CONF_DIR
    from rsn.pipeline.stagespec import StageSpec

    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose(config_name="config", overrides=overrides)
    cpu, wall = time.process_time(), time.perf_counter()
    result = execute(StageSpec.load("grasp_simulate"), grasp_simulate.run, cfg, workspace=root)
    return time.process_time() - cpu, time.perf_counter() - wall, result["metrics"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenes", type=int, default=2, help="scenes per type (5 types)")
    parser.add_argument("--protocols", default="olg,rg,arg")
    args = parser.parse_args()
    logging.basicConfig(level=logging.WARNING)
    with tempfile.TemporaryDirectory(prefix="bench-resume-") as tmp:
        root = Path(tmp)
        (root / "reports/grasp").mkdir(parents=True)
        for name in ("sigma.json", "depth_model.json"):
            shutil.copyfile(ROOT / "reports/grasp" / name, root / "reports/grasp" / name)
        overrides = [
            "profile=smoke",
            "tracking.enabled=false",
            f"paths.data={root / 'data'}",
            f"paths.reports={root / 'reports'}",
            "jobs=1",
            f"grasp.protocols=[{args.protocols}]",
            "grasp.trials_per_instrument=1",
            f"grasp.studies.powered.scenes_per_type={args.scenes}",
            "grasp.studies.sensitivity.scenes_per_type=1",
            "grasp.studies.sensitivity.added_angles_deg=[0]",
        ]
        memo = root / "data/grasp/memo/simulate"
        runs, digests = {}, {}
        for name in ("full", "resumed", "read back"):
            if name == "resumed":
                entries = sorted(memo.glob("[!.]*.pkl"))
                for path in entries[::2]:
                    path.unlink()
            runs[name] = _run(root, overrides)
            digests[name] = _digests(root)
        size = sum(path.stat().st_size for path in memo.glob("[!.]*.pkl"))
        count = len(list(memo.glob("[!.]*.pkl")))
    full_cpu, full_wall, full = runs["full"]
    print(
        f"grasp_simulate, smoke, {args.scenes} scenes per type x 5 types, "
        f"protocols {args.protocols}, 1 worker; memo {count} entries, {size / 1e6:.2f} MB"
    )
    print(f"{'run':<10} {'computed':>8} {'read':>5} {'CPU s':>8} {'wall s':>8} {'CPU ratio':>10}")
    for name, (cpu, wall, metrics) in runs.items():
        print(
            f"{name:<10} {metrics['memo_computed']:>8} {metrics['memo_reused']:>5} "
            f"{cpu:>8.2f} {wall:>8.2f} {cpu / full_cpu:>10.3f}"
        )
    resumed_cpu = runs["resumed"][0]
    fixed = runs["read back"][0]
    print(
        f"resumed - (full - read back) / 2 - read back = "
        f"{resumed_cpu - (full_cpu - fixed) / 2 - fixed:+.2f} CPU s (memo reads and noise)"
    )
    same = len(set(digests.values())) == 1
    print(f"outputs identical across the three runs: {same} ({digests['full'][:16]})")
    if not same:
        raise SystemExit("the memo changed an output")


if __name__ == "__main__":
    main()

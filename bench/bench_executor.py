"""Where the loops run: 2 Dask workers (a LocalCluster) against 2 loky workers.

Two figures, each a ratio measured in one run (``docs/cluster.md``):

* **efficiency on the powered study**: ``grasp_simulate``'s ``run`` on the first
  ``--scenes`` scenes per type of the powered study (OLG and RG, the committed sigma_ref and
  depth camera), under each executor, alternated (loky, dask, loky, dask; the faster of each
  kept): loky's wall time over Dask's (1 = as fast; the goal is >= 0.9). Both start cold, as a
  stage does (loky's reusable pool is shut down before each of its runs; the LocalCluster is new
  each time): each worker's first task pays its imports. The cluster's start is timed apart.
* **per-task overhead**: ``--tasks`` trivial tasks (a 1 ms busy loop) through
  ``joblib.Parallel`` under each executor: wall time per task, less the task's own 1 ms.

Run: ``python bench/bench_executor.py [--scenes 4] [--tasks 400]``.
"""

from __future__ import annotations

import argparse
import shutil
import tempfile
import time
from pathlib import Path

from hydra import compose, initialize_config_dir
from joblib import Parallel, delayed
from joblib.externals.loky import get_reusable_executor
from omegaconf import OmegaConf

from rsn.grasp import grasp_simulate as simulate
from rsn.pipeline.config import CONF_DIR
from rsn.pipeline.executor import executor
from rsn.pipeline.stagespec import StageSpec, place_paths, stage_view

REPO = CONF_DIR.parent
WHERE = {
    "loky": {"backend": "loky", "address": "local"},
    "dask": {"backend": "dask", "address": "local"},
}


def _busy(seconds: float) -> int:
    end, n = time.perf_counter() + seconds, 0
    while time.perf_counter() < end:
        n += 1
    return n


def _simulate_config(out: Path, scenes: int):
    overrides = [
        "tracking.enabled=false",
        f"paths.data={out / 'data'}",
        f"paths.reports={out / 'reports'}",
        "grasp.protocols=[olg,rg]",
        f"grasp.studies.powered.scenes_per_type={scenes}",
        f"grasp.studies.powered.batch_size={scenes}",
        f"grasp.trials_per_instrument={scenes}",
        "grasp.studies.sensitivity.scenes_per_type=1",
        "grasp.studies.sensitivity.added_angles_deg=[0]",
    ]
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        resolved = OmegaConf.to_container(
            compose(config_name="config", overrides=overrides), resolve=True
        )
    spec = StageSpec.load("grasp_simulate")
    paths = place_paths(resolved["paths"], spec, workspace=REPO, job_dir=None)
    cfg = stage_view(resolved, spec, paths)
    for name in ("grasp_sigma", "grasp_depth_model"):
        target = Path(cfg.paths[name])
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(REPO / "reports/grasp" / target.name, target)
    return cfg


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenes", type=int, default=4)
    parser.add_argument("--tasks", type=int, default=400)
    args = parser.parse_args()
    study: dict[str, list[float]] = {}
    tasks: dict[str, list[float]] = {}
    start_cost = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, name in enumerate(("loky", "dask", "loky", "dask")):
            cfg = _simulate_config(Path(tmp) / f"{name}{k}", args.scenes)
            get_reusable_executor().shutdown(wait=True)
            begin = time.perf_counter()
            with executor({"executor": WHERE[name], "jobs": 2}):
                up = time.perf_counter()
                simulate.run(cfg)
                ran = time.perf_counter()
                Parallel(n_jobs=2)(delayed(_busy)(0.001) for _ in range(args.tasks))
                done = time.perf_counter()
            start_cost.append((name, up - begin))
            study.setdefault(name, []).append(ran - up)
            tasks.setdefault(name, []).append((done - ran) / args.tasks * 2 - 0.001)
    loky, dask = min(study["loky"]), min(study["dask"])
    print(f"powered study, {args.scenes} scenes per type, OLG and RG, 2 workers:")
    print(f"  loky {loky:.1f} s, dask {dask:.1f} s: efficiency {loky / dask:.2f}")
    runs = (f"{name} {seconds:.1f} s" for name, times in study.items() for seconds in times)
    print("  every run: " + ", ".join(runs))
    print("  executor start: " + ", ".join(f"{n} {s:.2f} s" for n, s in start_cost))
    per = {name: min(values) * 1000 for name, values in tasks.items()}
    print(f"per-task overhead ({args.tasks} tasks of 1 ms, per worker):")
    print(f"  loky {per['loky']:.2f} ms, dask {per['dask']:.2f} ms")


if __name__ == "__main__":
    main()

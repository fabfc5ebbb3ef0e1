"""Results never depend on where they ran: the smoke profile's augmentation, segmentation and
grasp stages write byte-identical outputs under loky with 1 and 2 workers and on a 2-worker
Dask LocalCluster, also when a Dask worker is killed mid-study."""

from __future__ import annotations

import os
import shutil
import signal
import threading
from pathlib import Path

import pytest
from digests import output_digests

from rsn.augment import augment_segmentation
from rsn.grasp import grasp_calibrate_sigma as calibrate_sigma
from rsn.grasp import grasp_sensing_bench as sensing_bench
from rsn.grasp import grasp_simulate as simulate
from rsn.pipeline.executor import executor
from rsn.segmentation import segment_proposed

REPO = Path(__file__).resolve().parents[1]

LOKY_1 = {"backend": "loky", "address": "local"}
DASK = {"backend": "dask", "address": "local"}
SIMULATE = (
    "grasp.trials_per_instrument=1",
    "grasp.studies.powered.scenes_per_type=1",
    "grasp.studies.sensitivity.scenes_per_type=1",
    "grasp.studies.sensitivity.added_angles_deg=[0]",
)
BENCH = (
    "grasp.bench.plate_tilts_deg=[0,10]",
    "grasp.bench.azimuths=2",
    "grasp.bench.instrument_tilts_deg=[10]",
    "grasp.bench.instrument_azimuths=[0]",
)


def _run_all(stage_config, raw_root: Path, out: Path, where: dict, jobs: int) -> dict:
    """The smoke profile's augment_segmentation, segment_proposed, grasp_sensing_bench,
    grasp_calibrate_sigma and grasp_simulate (the bench and the simulation on fewer probes and
    scenes), every output under `out` (the depth camera: the committed grasp_depth_model fit);
    their digests."""
    paths = (f"paths.data={out / 'data'}", f"paths.reports={out / 'reports'}")
    configs = [
        (augment_segmentation, stage_config("augment_segmentation", *paths)),
        (segment_proposed, stage_config("segment_proposed", *paths)),
        (sensing_bench, stage_config("grasp_sensing_bench", *paths, *BENCH)),
        (calibrate_sigma, stage_config("grasp_calibrate_sigma", *paths)),
        (simulate, stage_config("grasp_simulate", *paths, *SIMULATE)),
    ]
    raw = Path(configs[0][1].paths.raw)
    raw.parent.mkdir(parents=True, exist_ok=True)
    raw.symlink_to(raw_root, target_is_directory=True)
    fitted = Path(configs[-1][1].paths.grasp_depth_model)
    fitted.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(REPO / "reports/grasp/depth_model.json", fitted)
    with executor({"executor": where, "jobs": jobs}):
        for module, cfg in configs:
            module.run(cfg)
    raw.unlink()
    return output_digests(out)


def test_every_backend_writes_the_same_bytes(stage_config, raw_root, tmp_path):
    runs = {
        name: _run_all(stage_config, raw_root, tmp_path / name, where, jobs)
        for name, where, jobs in (("loky1", LOKY_1, 1), ("loky2", LOKY_1, 2), ("dask2", DASK, 2))
    }
    assert len(runs["loky1"]) > 10
    for name, digests in runs.items():
        assert digests == runs["loky1"], name


def test_a_killed_dask_worker_is_retried_and_the_output_is_the_same(stage_config, tmp_path):
    def bench(out: Path):
        return stage_config(
            "grasp_sensing_bench", f"paths.data={out}/data", f"paths.reports={out}/reports", *BENCH
        )

    with executor({"executor": LOKY_1, "jobs": 1}):
        sensing_bench.run(bench(tmp_path / "loky"))
    killed: list[int] = []
    with executor({"executor": DASK, "jobs": 2}) as client:
        pids = client.run(os.getpid)  # worker address -> its process id

        def kill_a_busy_worker() -> None:
            # Once a worker holds a task, take it down with SIGKILL (a node lost mid-study).
            while not (busy := [w for w, tasks in client.processing().items() if tasks]):
                threading.Event().wait(0.02)
            os.kill(pids[busy[0]], signal.SIGKILL)
            killed.append(pids[busy[0]])

        killer = threading.Thread(target=kill_a_busy_worker, daemon=True)
        killer.start()
        sensing_bench.run(bench(tmp_path / "dask"))
        killer.join(timeout=5)
        client.wait_for_workers(2, timeout=30)
        after = client.run(os.getpid)
    # One worker was killed and a new process took its place.
    assert len(killed) == 1 and killed[0] in pids.values() and killed[0] not in after.values()
    assert output_digests(tmp_path / "dask") == output_digests(tmp_path / "loky")


def test_an_unreachable_scheduler_is_one_line_naming_the_key() -> None:
    where = {"executor": {"backend": "dask", "address": "tcp://127.0.0.1:9"}, "jobs": 1}
    message = r"executor.address=tcp://127.0.0.1:9: no Dask scheduler"
    with pytest.raises(ValueError, match=message), executor(where):
        pass

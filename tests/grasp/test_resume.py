"""Resumable studies (rsn.memo in the grasp stages): a study killed with SIGKILL resumes with the
units it had finished and writes the same bytes as an uninterrupted run; a corrupt entry is
named and recomputed; a key that matters misses every unit, more units keep the old ones."""

from __future__ import annotations

import json
import logging
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from digests import output_digests
from omegaconf import OmegaConf

from rsn.grasp import grasp_sensing_bench as sensing_bench
from rsn.grasp import grasp_simulate as simulate
from rsn.grasp import grasp_tray
from rsn.grasp.control.forces import Calibration
from rsn.grasp.studies.paired_scene import run_scene
from rsn.memo import Memo

REPO = Path(__file__).resolve().parents[2]
SRC = REPO / "src"
# 30 probes (20 on the plate, 10 on the instruments), ~0.1 s each.
BENCH = (
    "grasp.bench.plate_tilts_deg=[0,5,10,15,20]",
    "grasp.bench.azimuths=4",
    "grasp.bench.instrument_tilts_deg=[10]",
    "grasp.bench.instrument_azimuths=[0,90]",
)
# Five scenes (one per type), OLG only.
SIMULATE = (
    "grasp.protocols=[olg]",
    "grasp.trials_per_instrument=1",
    "grasp.studies.powered.scenes_per_type=1",
    "grasp.studies.sensitivity.scenes_per_type=1",
    "grasp.studies.sensitivity.added_angles_deg=[0]",
)
# The stage's run through the wrapper (rsn.pipeline.cli.execute), in a child process: the
# smoke profile, every output below ROOT.
CHILD = """
import importlib, logging, sys
from pathlib import Path
from hydra import compose, initialize_config_dir
from rsn.pipeline.cli import LOG_FORMAT, execute
from rsn.pipeline.config import CONF_DIR
from rsn.pipeline.stagespec import StageSpec
logging.basicConfig(level=logging.INFO, format=LOG_FORMAT)
stage, root, *overrides = sys.argv[1:]
with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
    cfg = compose(config_name="config", overrides=[
        "profile=smoke", "tracking.enabled=false", f"paths.data={root}/data",
        f"paths.reports={root}/reports", *overrides])
execute(StageSpec.load(stage), importlib.import_module(f"rsn.grasp.{stage}").run, cfg,
        workspace=Path(root))
"""
COUNTS = re.compile(r"memo (\S+): (\d+) of (\d+) \w[\w ]* computed, (\d+) read back")


def _inputs(root: Path) -> None:
    """What grasp_simulate reads: sigma_ref and the fitted depth camera (the committed ones)."""
    folder = root / "reports/grasp"
    folder.mkdir(parents=True, exist_ok=True)
    for name in ("sigma.json", "depth_model.json"):
        shutil.copyfile(REPO / "reports/grasp" / name, folder / name)


def _command(stage: str, root: Path, *overrides: str) -> list[str]:
    return [sys.executable, "-c", CHILD, stage, str(root), *overrides]


def _env() -> dict[str, str]:
    return {**os.environ, "PYTHONPATH": str(SRC)}


def _run(stage: str, root: Path, *overrides: str) -> dict[str, int]:
    """Run the stage to the end; the memo's counts from its log line."""
    done = subprocess.run(
        _command(stage, root, *overrides), env=_env(), capture_output=True, text=True, cwd=root
    )
    assert done.returncode == 0, done.stderr[-3000:]
    found = COUNTS.findall(done.stderr)
    assert len(found) == 1, done.stderr[-3000:]
    _, computed, total, reused = found[0]
    return {"computed": int(computed), "total": int(total), "reused": int(reused)}


def _kill_midway(stage: str, root: Path, memo: Path, total: int, *overrides: str) -> int:
    """Start the stage, SIGKILL its process group once `memo` holds some of the `total` units;
    the number of units it left."""
    child = subprocess.Popen(
        _command(stage, root, *overrides),
        env=_env(),
        cwd=root,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        while len(_entries(memo)) < max(1, total // 3):
            assert child.poll() is None, "the stage ended before it could be killed"
            time.sleep(0.01)
    finally:
        if child.poll() is None:
            os.killpg(child.pid, signal.SIGKILL)
        child.wait()
    return len(_entries(memo))


def _outputs(root: Path) -> dict[str, str]:
    """Digests of the stage's outputs, the memo left out (it is a cache)."""
    return {k: v for k, v in output_digests(root).items() if "/memo/" not in k}


def _entries(memo: Path) -> dict[str, int]:
    """The memo's finished entries and their mtimes (not the temporaries, ``.KEY.pkl.tmp-*``,
    of a write in progress)."""
    return {
        path.name: path.stat().st_mtime_ns
        for path in memo.glob("*.pkl")
        if not path.name.startswith(".")
    }


def _kill_and_resume(
    tmp_path: Path, stage: str, memo_key: str, total: int, *overrides: str, read_back: bool
):
    cold, resumed = tmp_path / "cold", tmp_path / "resumed"
    for root in (cold, resumed):
        root.mkdir()
        if stage == "grasp_simulate":
            _inputs(root)
    whole = _run(stage, cold, *overrides)
    assert whole == {"computed": total, "total": total, "reused": 0}
    memo = resumed / "data/grasp/memo" / memo_key
    left = _kill_midway(stage, resumed, memo, total, *overrides)
    assert 0 < left < total, left
    before = _entries(memo)
    again = _run(stage, resumed, *overrides)
    # Only the missing units were computed; the finished ones were read, not rewritten.
    assert again == {"computed": total - left, "total": total, "reused": left}
    assert {k: v for k, v in _entries(memo).items() if k in before} == before
    assert sorted(p.name for p in memo.iterdir()) == sorted(_entries(memo))  # no temporary left
    assert _outputs(resumed) == _outputs(cold) and len(_outputs(cold)) >= 1
    print(f"{stage}: killed with {left} of {total} units done; the rerun computed")
    print(f"  {again['computed']}, read back {again['reused']}; outputs {_outputs(cold)}")
    if read_back:  # a third run reads everything back and still writes the same bytes
        assert _run(stage, resumed, *overrides)["computed"] == 0
        assert _outputs(resumed) == _outputs(cold)
    return _outputs(cold), left


def test_a_killed_sensing_bench_resumes_with_the_probes_it_finished(tmp_path: Path) -> None:
    outputs, left = _kill_and_resume(
        tmp_path, "grasp_sensing_bench", "sensing_bench", 30, *BENCH, "jobs=2", read_back=False
    )
    assert list(outputs) == ["data/grasp/sensing_bench.csv"]  # (read back whole: next tests)


@pytest.mark.slow  # five scenes three times in the rig, ~70 s on 2 busy cores
def test_a_killed_simulation_resumes_with_the_scenes_it_finished(tmp_path: Path) -> None:
    outputs, _ = _kill_and_resume(
        tmp_path, "grasp_simulate", "simulate", 5, *SIMULATE, "jobs=2", read_back=True
    )
    assert "data/grasp/trials.csv" in outputs and "reports/grasp/simulation.json" in outputs
    assert sum(k.startswith("data/grasp/traces/") for k in outputs) == 3 * 5  # three studies


def _bench(stage_config, *overrides: str):
    return stage_config("grasp_sensing_bench", *BENCH, *overrides)


def test_a_corrupt_probe_is_named_recomputed_and_the_table_is_the_same(
    stage_config, caplog: pytest.LogCaptureFixture
) -> None:
    cfg = _bench(stage_config)
    cold = sensing_bench.run(cfg)["metrics"]
    table = Path(cfg.paths.grasp_sensing_bench).read_bytes()
    assert (cold["memo_computed"], cold["memo_reused"]) == (30, 0)
    entries = sorted(Path(cfg.paths.grasp_memo_sensing_bench).glob("*.pkl"))
    assert len(entries) == 30
    bad = entries[7]
    data = bytearray(bad.read_bytes())
    data[-5] ^= 0x5A  # one byte of the payload flipped
    bad.write_bytes(bytes(data))
    entries[3].write_bytes(entries[3].read_bytes()[:100])  # and one truncated
    with caplog.at_level(logging.INFO, logger="rsn"):
        again = sensing_bench.run(cfg)["metrics"]
    assert (again["memo_computed"], again["memo_reused"]) == (2, 28)
    warnings = [r.getMessage() for r in caplog.records if r.levelno == logging.WARNING]
    assert len(warnings) == 2
    assert any(str(bad) in w and "checksum mismatch" in w for w in warnings)
    assert any(str(entries[3]) in w and "truncated" in w for w in warnings)
    assert Path(cfg.paths.grasp_sensing_bench).read_bytes() == table
    # The memo's table is the one a run without the memo writes.
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    memoless, counts = sensing_bench.run_bench(grasp, int(cfg.seed), 1, _calibration(cfg))
    assert counts == {}
    assert memoless.to_csv(index=False, float_format="%.4f").encode() == table


def _calibration(cfg):
    from rsn.grasp.control.motions import Gains
    from rsn.grasp.control.sensor_calibration import calibrate, sensor_gains
    from rsn.grasp.sim.world import RigParams

    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    params = RigParams.from_config(grasp["rig"])
    gains = sensor_gains(int(cfg.seed), params.sensor_gain_spread)
    return calibrate(
        params, Gains.from_config(grasp["control"]), gains, int(cfg.seed), **grasp["calibration"]
    )


def test_a_key_that_matters_misses_every_probe_and_more_probes_keep_the_old(stage_config):
    counts = {}
    for name, overrides in (
        ("cold", ()),
        ("threshold", ("grasp.control.press_threshold=0.06",)),
        ("seed", ("seed=2",)),
        ("more", ("grasp.bench.instrument_azimuths=[0,90,180]",)),
        ("goal", ("grasp.bench.goal_max_tilt_deg=12",)),
    ):
        metrics = sensing_bench.run(_bench(stage_config, *overrides))["metrics"]
        counts[name] = (metrics["memo_computed"], metrics["memo_reused"])
    assert counts == {
        "cold": (30, 0),
        "threshold": (30, 0),
        "seed": (30, 0),
        "more": (5, 30),  # the five new probes (one azimuth more per instrument type)
        "goal": (0, 30),  # only the summary reads it
    }


def _scene_keys(stage_config, tmp_path: Path, *overrides: str) -> list[str]:
    """The memo keys of grasp_simulate's scenes under `overrides` (nothing simulated: the
    calibration, gains and sigma_ref a scene receives are stand-ins that follow the seed and
    the calibration settings)."""
    cfg = stage_config("grasp_simulate", *overrides)
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    seed = int(cfg.seed)
    stream = np.random.default_rng([seed, int(grasp["calibration"]["press_mm"] * 1000)])
    calibration = Calibration(stream.uniform(0, 1, 4), stream.uniform(2, 3, 4))
    memo = Memo(tmp_path / "memo", run_scene, packages=simulate.PACKAGES)
    units = simulate.scene_units(grasp, seed, calibration, stream.uniform(0.9, 1.1, 4), 0.01)
    return [memo.key(unit) for unit in units]


def test_scene_keys_follow_what_determines_a_scene(stage_config, tmp_path: Path) -> None:
    base = _scene_keys(stage_config, tmp_path, *SIMULATE)
    assert len(base) == len(set(base)) == 5
    for relevant in (
        "grasp.control.press_threshold=0.06",
        "grasp.rig.sensor_noise=0.02",
        "grasp.settle_s=0.4",
        "grasp.calibration.press_mm=2.5",
        "seed=2",
    ):
        changed = _scene_keys(stage_config, tmp_path, *SIMULATE, relevant)
        assert not set(changed) & set(base), relevant
    more = _scene_keys(
        stage_config,
        tmp_path,
        *SIMULATE[:2],
        "grasp.studies.powered.scenes_per_type=2",
        *SIMULATE[3:],
    )
    # The five old scenes keep their keys, five new ones come (the paper row and the sensitivity
    # study's zero level are relabelled copies, not runs); the sensitivity protocols change
    # nothing when that study has no level of its own.
    assert set(base) < set(more) and len(more) == 10
    same = _scene_keys(
        stage_config, tmp_path, *SIMULATE, "grasp.studies.sensitivity.protocols=[rg]"
    )
    assert same == base


def test_a_scene_reads_no_study_count(stage_config) -> None:
    # What a scene receives holds none of the keys that only say which scenes there are.
    cfg = stage_config("grasp_simulate", *SIMULATE)
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    unit = simulate.scene_units(grasp, 1, None, np.ones(4), 0.01)[0]
    assert not set(simulate.STUDY_KEYS) & set(unit["grasp"])
    assert {"rig", "control", "camera", "pose", "noise", "adaptive"} <= set(unit["grasp"])


@pytest.mark.slow  # two trays x two protocols in the rig, twice, ~50 s
def test_the_tray_study_reads_its_clearings_back_and_writes_the_same_bytes(
    stage_config, write_depth_model
) -> None:
    overrides = ("grasp.tray.protocols=[olg,rg]", "grasp.tray.attempts_per_instrument=0.1")
    cfg = stage_config("grasp_tray", *overrides)
    Path(cfg.paths.grasp_sigma).parent.mkdir(parents=True, exist_ok=True)
    Path(cfg.paths.grasp_sigma).write_text(json.dumps({"sigma_ref": 0.0082}))
    write_depth_model(cfg)
    root = Path(cfg.paths.data).parent
    cold = grasp_tray.run(cfg)["metrics"]
    first = _outputs(root)
    assert (cold["settle_memo_computed"], cold["memo_computed"]) == (2, 4)
    # One clearing lost (as if killed before it finished): only it is computed again.
    memo = Path(cfg.paths.grasp_memo_tray)
    entries = sorted(memo.glob("*.pkl"), key=lambda p: p.stat().st_mtime_ns)
    entries[-1].unlink()
    again = grasp_tray.run(cfg)["metrics"]
    assert (again["settle_memo_computed"], again["settle_memo_reused"]) == (0, 2)
    assert (again["memo_computed"], again["memo_reused"]) == (1, 3)
    assert _outputs(root) == first
    assert pd.read_csv(cfg.paths.grasp_tray_attempts)["tray"].nunique() == 2

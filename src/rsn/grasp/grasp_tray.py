"""DVC stage ``grasp_tray``: clearing whole trays under each protocol, paired.

``grasp.tray.trays`` seeded trays (:mod:`rsn.grasp.sim.full_tray`), each settled once and cleared
under every protocol of ``grasp.tray.protocols`` from that same settled start
(:mod:`rsn.grasp.studies.tray_clearing`), with the same camera noise per attempt number. Protocols
that :data:`rsn.grasp.analysis.traces.PROTOCOLS` does not know yet (``arg`` before the adaptive
protocol lands) are not run: a warning, and ``tray.json`` lists them under ``not_run``. The sensors
are calibrated in the rig as in ``grasp_simulate``; sigma_ref comes from ``grasp_calibrate_sigma``.
Trays and protocols run in parallel (joblib over ``cfg.jobs``; each job its own pybullet worlds, so
the worker count never changes a result).

Outputs: ``paths.grasp_tray_attempts`` (one row per attempt), ``paths.grasp_tray`` (the
metrics per protocol, :mod:`rsn.grasp.analysis.tray_metrics`; simulated seconds only, wall time goes
to MLflow) and the figures under ``paths.grasp_tray_figures`` (:mod:`rsn.grasp.figures.tray`).

Each settled tray and each clearing of a tray under a protocol is kept in ``paths.grasp_memo_tray``
(:mod:`rsn.memo`; a clearing keyed by the settled tray itself, the protocol, the ``grasp`` settings
it receives, the seed, the calibration, the gains, sigma_ref and the code): a killed study resumes
with what it had finished, and the outputs are the same bytes either way.
"""

from __future__ import annotations

import logging
import time

import pandas as pd
from joblib import Parallel, delayed
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from rsn.grasp.analysis.sigma_ref import read_sigma_ref
from rsn.grasp.analysis.traces import PROTOCOLS
from rsn.grasp.analysis.tray_metrics import tray_metrics
from rsn.grasp.control.sensor_calibration import calibrated_sensors
from rsn.grasp.figures.tray import remaining_figure, snapshot_figure
from rsn.grasp.perception.depth_model import camera_settings
from rsn.grasp.sim.full_tray import Tray, settled_tray
from rsn.grasp.sim.instruments import mayo_set
from rsn.grasp.sim.world import rig_world
from rsn.grasp.studies.tray_clearing import clear_tray
from rsn.io import atomic_path, write_json
from rsn.memo import Memo

log = logging.getLogger("rsn")
# What says which trays and protocols there are (or draws the figure, or the bootstrap), never
# how a tray is cleared: not handed to a clearing, so not in its memo key. More trays clear only
# the new ones.
STUDY_KEYS = ("trays", "protocols", "figure_tray", "snapshot_every", "bootstrap")
# What settling a tray reads.
SETTLE_KEYS = ("rig", "settle_s", "standing_fraction")
# Installed distributions whose versions are part of a memo key.
PACKAGES = ("numpy", "pandas", "pybullet", "scipy")


def _settle(index: int, grasp: dict, seed: int) -> Tray:
    with rig_world(grasp["rig"]) as (client, params):
        steps = int(round(grasp["settle_s"] / params.time_step))
        return settled_tray(
            client, index, seed, standing_fraction=grasp["standing_fraction"], settle_steps=steps
        )


def _prefixed(counts: dict[str, int], prefix: str) -> dict[str, int]:
    return {prefix + key: value for key, value in counts.items()}


def _protocols(settings: dict) -> tuple[list[str], list[str]]:
    wanted = list(settings["protocols"])
    if not wanted:
        raise ValueError("grasp.tray.protocols is empty: name at least one protocol")
    return [p for p in wanted if p in PROTOCOLS], [p for p in wanted if p not in PROTOCOLS]


def run(cfg: DictConfig) -> dict:
    """Stage entry: settle the trays, clear each under every protocol, write the outputs."""
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    settings, seed = grasp["tray"], int(cfg.seed)
    trays = int(settings["trays"])
    if trays < 1:
        raise ValueError(f"grasp.tray.trays = {trays}: need at least one tray")
    protocols, not_run = _protocols(settings)
    if not_run:
        log.warning("grasp_tray: protocols %s are not implemented here; not run", not_run)
    sigma_ref = read_sigma_ref(cfg.paths.grasp_sigma)
    grasp["camera"] = camera_settings(grasp["camera"], cfg.paths.grasp_depth_model)
    gains, calibration = calibrated_sensors(grasp, seed)
    start = time.perf_counter()
    jobs = int(cfg.jobs)
    folder = cfg.paths.grasp_memo_tray
    settle = Memo(folder, _settle, packages=PACKAGES)
    settle_grasp = {key: grasp[key] for key in SETTLE_KEYS}
    settled = Parallel(n_jobs=jobs)(
        delayed(settle)(index=k, grasp=settle_grasp, seed=seed) for k in range(trays)
    )
    counts = _prefixed(settle.report(settled, log, "settled trays"), "settle_")
    figure_tray = int(settings["figure_tray"]) % trays
    every = int(settings["snapshot_every"])
    work = [(outcome.value, p) for outcome in settled for p in protocols]
    clear = Memo(folder, clear_tray, packages=PACKAGES)
    clear_grasp = {
        **grasp,
        "tray": {k: v for k, v in settings.items() if k not in STUDY_KEYS},
    }
    outcomes = Parallel(n_jobs=jobs)(
        delayed(clear)(
            tray=tray,
            protocol=protocol,
            grasp=clear_grasp,
            seed=seed,
            calibration=calibration,
            gains=gains,
            sigma_ref=sigma_ref,
            snapshot_every=every if tray.index == figure_tray else None,
        )
        for tray, protocol in tqdm(work, desc="grasp trays")
    )
    wall = time.perf_counter() - start
    counts |= clear.report(outcomes, log, "tray clearings")
    results = [outcome.value for outcome in outcomes]
    attempts = pd.DataFrame([row for rows, _ in results for row in rows])
    with atomic_path(cfg.paths.grasp_tray_attempts) as tmp:
        attempts.to_csv(tmp, index=False, float_format="%.6g")
    instruments = len(mayo_set())
    metrics = tray_metrics(
        attempts,
        instruments=instruments,
        resamples=int(settings["bootstrap"]["resamples"]),
        confidence=float(settings["bootstrap"]["confidence"]),
        seed=seed,
    )
    write_json(
        cfg.paths.grasp_tray,
        {
            **metrics,
            "not_run": not_run,
            "instruments_per_tray": instruments,
            "interval": "percentile bootstrap over trays",
            "confidence": float(settings["bootstrap"]["confidence"]),
        },
    )
    snapshots = {p: s for (tray, p), (_, s) in zip(work, results, strict=True) if s}
    snapshot_figure(snapshots, cfg.paths.grasp_tray_figures, tray=figure_tray)
    remaining_figure(attempts, cfg.paths.grasp_tray_figures, instruments=instruments)
    flat = {
        f"{p}.{k}": v
        for p, m in metrics.items()
        for k, v in m.items()
        if isinstance(v, int | float)
    }
    simulated = float(attempts["duration_s"].sum())
    return {
        "metrics": flat | {"wall_s": wall, "simulated_s_per_wall_s": simulated / wall} | counts,
        "artifacts": [cfg.paths.grasp_tray, cfg.paths.grasp_tray_attempts],
    }

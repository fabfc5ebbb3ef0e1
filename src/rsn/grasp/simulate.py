"""DVC stage ``grasp_simulate``: the grasping experiment in the rig, one force trace per trial.

``grasp.trials_per_instrument`` trials per instrument type per protocol (paper: 10, so 50
picks per protocol), run in parallel (joblib, ``grasp.n_jobs``), each in its own pybullet
world. The sensors are calibrated once (:func:`rsn.grasp.protocol.calibrate`) and sigma_ref
comes from ``grasp_calibrate_sigma`` (``paths.grasp_sigma``).

Outputs: ``paths.grasp_traces`` (one CSV per trial, :mod:`rsn.grasp.traces`),
``paths.grasp_trials`` (one row per trial: outcome, flat/standing truth and call, corrections,
simulated time) and ``paths.grasp_simulation`` (calibration, sigma_ref, timing).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import pandas as pd
from joblib import Parallel, delayed
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from rsn.grasp.instruments import TYPES
from rsn.grasp.protocol import TrialSpec, calibrate, run_trial, sensor_gains
from rsn.grasp.rig import RigParams
from rsn.grasp.traces import PROTOCOLS, write_trace
from rsn.io import atomic_path, write_json


def read_sigma_ref(path: str | Path) -> float:
    """sigma_ref from ``grasp_calibrate_sigma``'s JSON at `path`."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: missing; run stage grasp_calibrate_sigma first")
    try:
        return float(json.loads(path.read_text(encoding="utf-8"))["sigma_ref"])
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
        raise ValueError(f"{path}: no numeric sigma_ref ({error})") from None


def trial_specs(protocols: list[str], trials_per_instrument: int) -> list[TrialSpec]:
    """Every trial of the experiment: protocol x instrument type x repetition."""
    unknown = sorted(set(protocols) - set(PROTOCOLS))
    if unknown:
        raise ValueError(f"grasp.protocols: unknown {unknown}; expected some of {PROTOCOLS}")
    if trials_per_instrument < 1:
        raise ValueError(f"grasp.trials_per_instrument = {trials_per_instrument}: need at least 1")
    return [
        TrialSpec(protocol, instrument, index)
        for instrument in TYPES
        for index in range(trials_per_instrument)
        for protocol in protocols
    ]


def run(cfg: DictConfig) -> dict:
    """Stage entry: calibrate, run every trial, write traces and summaries."""
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    seed = int(cfg.seed)
    sigma_ref = read_sigma_ref(cfg.paths.grasp_sigma)
    params = RigParams.from_config(grasp["rig"])
    gains = sensor_gains(seed, params.sensor_gain_spread)
    calibration = calibrate(params, gains, seed, **grasp["calibration"])
    specs = trial_specs(grasp["protocols"], int(grasp["trials_per_instrument"]))
    start = time.perf_counter()
    results = Parallel(n_jobs=grasp["n_jobs"])(
        delayed(run_trial)(spec, grasp, seed, calibration, gains, sigma_ref)
        for spec in tqdm(specs, desc="grasp trials")
    )
    wall = time.perf_counter() - start
    with atomic_path(cfg.paths.grasp_traces, directory=True) as folder:
        for spec, (trace, _) in zip(specs, results, strict=True):
            write_trace(folder / f"{spec.name}.csv", trace)
    trials = pd.DataFrame([summary for _, summary in results])
    trials["picked"] = trials["picked"].map(";".join)
    with atomic_path(cfg.paths.grasp_trials) as tmp:
        trials.to_csv(tmp, index=False)
    simulated = float(trials["sim_time_s"].sum())
    metrics = {
        "trials": len(specs),
        "sigma_ref": sigma_ref,
        "pose_call_accuracy": float(
            (trials["standing_true"] == trials["standing_estimated"]).mean()
        ),
        "standing_trials": int(trials["standing_true"].sum()),
        "simulated_s": simulated,
        "n_jobs": int(grasp["n_jobs"]),
        "calibration": calibration.to_dict(),
        "sensor_gains": gains.tolist(),
    }
    write_json(cfg.paths.grasp_simulation, metrics)
    # Wall-clock figures go to MLflow only: the metrics file must be the same for the same config.
    timing = {"trials_wall_s": wall, "simulated_s_per_wall_s": simulated / wall}
    return {
        "metrics": {k: v for k, v in metrics.items() if k not in ("calibration", "sensor_gains")}
        | timing,
        "artifacts": [cfg.paths.grasp_simulation, cfg.paths.grasp_trials],
    }

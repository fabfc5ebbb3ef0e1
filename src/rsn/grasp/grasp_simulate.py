"""DVC stage ``grasp_simulate``: the grasping experiment in the rig, three studies, paired.

Studies (``grasp.studies``), each a list of scenes per instrument type, every scene picked
under every protocol from the same settled start with the same pose error (the pairing):

* ``powered``: ``scenes_per_type`` (>= 50) scenes per type in batches of ``batch_size``
  (the spread between batches);
* ``paper``: the paper's row, ``grasp.trials_per_instrument`` (10) scenes per type: the
  powered study's first 10 scenes per type, relabelled (the same simulation; so the paper row
  is a subset of the powered study, not independent of it);
* ``sensitivity``: the dose-response study, ``scenes_per_type`` scenes per type at each added
  orientation error of ``added_angles_deg`` (:mod:`rsn.grasp.perception.camera`) under its own
  ``protocols`` (OLG and RG); its zero level is the powered study's first scenes,
  relabelled, and its other levels have their own scenes.

Scenes come from one stream per study (``rng(seed, "grasp", "scene", study, type, scene)``)
and run in parallel (joblib over ``cfg.jobs``, which never changes a result: each scene is
its own pybullet worlds). The sensors are calibrated once in the rig
(:func:`rsn.grasp.control.sensor_calibration.calibrate`); sigma_ref comes from
``grasp_calibrate_sigma``.

Outputs: ``paths.grasp_traces`` (one CSV per trial, :mod:`rsn.grasp.analysis.traces`),
``paths.grasp_trials`` (one row per trial) and ``paths.grasp_simulation`` (calibration,
sigma_ref, per-study trial counts, simulated seconds; wall-clock times go to MLflow only).

Each scene's result is kept in ``paths.grasp_memo_simulate`` (:mod:`rsn.memo`, keyed by the
scene, its protocols, the ``grasp`` settings a scene receives, the seed, the calibration, the
gains, sigma_ref and the code): a killed study resumes with the scenes it had finished, and more
scenes per type compute only the new ones. The outputs are the same bytes either way.
"""

from __future__ import annotations

import logging
import time

import pandas as pd
from joblib import Parallel, delayed
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from rsn.grasp.analysis.outcomes import STUDIES
from rsn.grasp.analysis.sigma_ref import read_sigma_ref
from rsn.grasp.analysis.traces import PROTOCOLS, write_trace
from rsn.grasp.control.sensor_calibration import calibrated_sensors
from rsn.grasp.perception.depth_model import camera_settings
from rsn.grasp.sim.instruments import TYPES
from rsn.grasp.studies.paired_scene import SceneSpec, run_scene
from rsn.io import atomic_path, write_json
from rsn.memo import Memo

log = logging.getLogger("rsn")
# What says which scenes there are, never how one runs: not handed to a scene, so not in its
# memo key (a scene gets its SceneSpec and protocols instead). More scenes recompute only those.
STUDY_KEYS = ("trials_per_instrument", "protocols", "studies")
# Installed distributions whose versions are part of a scene's memo key.
PACKAGES = ("numpy", "pandas", "pybullet", "scipy")


def scene_specs(grasp: dict) -> list[SceneSpec]:
    """The scenes to simulate: the powered study's and the sensitivity study's nonzero levels.

    The paper row and the sensitivity study's zero level are the powered study's first
    scenes (:func:`relabel`), so they cost nothing extra.
    """
    unknown = sorted(set(grasp["protocols"]) - set(PROTOCOLS))
    if unknown:
        raise ValueError(f"grasp.protocols: unknown {unknown}; expected some of {PROTOCOLS}")
    powered, sensitivity = grasp["studies"]["powered"], grasp["studies"]["sensitivity"]
    counts = _counts(grasp)
    if counts["paper"] > counts["powered"] or (
        0 in sensitivity["added_angles_deg"] and counts["sensitivity"] > counts["powered"]
    ):
        raise ValueError(
            f"grasp: the paper row ({counts['paper']}) and the sensitivity study's zero level "
            f"({counts['sensitivity']}) reuse the powered study's scenes: "
            f"grasp.studies.powered.scenes_per_type = {counts['powered']} is too few"
        )
    batch = max(1, int(powered["batch_size"]))
    specs = [
        SceneSpec("powered", name, k, k // batch)
        for name in TYPES
        for k in range(counts["powered"])
    ]
    specs += [
        SceneSpec("sensitivity", name, k, 0, float(angle))
        for angle in sensitivity["added_angles_deg"]
        if angle != 0
        for name in TYPES
        for k in range(counts["sensitivity"])
    ]
    return specs


def scene_units(grasp: dict, seed: int, calibration, gains, sigma_ref: float) -> list[dict]:
    """:func:`~rsn.grasp.studies.paired_scene.run_scene`'s keyword arguments for each scene of
    :func:`scene_specs`: what a scene receives, and so its memo key (:mod:`rsn.memo`).

    The ``grasp`` settings a scene gets leave out :data:`STUDY_KEYS` (which scenes there are:
    its spec and protocols say which one it is), so more scenes leave the others' keys alone.
    """
    scene_grasp = {key: value for key, value in grasp.items() if key not in STUDY_KEYS}
    return [
        {
            "spec": spec,
            "protocols": _protocols(spec, grasp),
            "grasp": scene_grasp,
            "seed": seed,
            "calibration": calibration,
            "gains": gains,
            "sigma_ref": sigma_ref,
        }
        for spec in scene_specs(grasp)
    ]


def _protocols(spec: SceneSpec, grasp: dict) -> list[str]:
    # The sensitivity (dose-response) study compares OLG and RG only
    # (grasp.studies.sensitivity.protocols); every other study runs grasp.protocols.
    if spec.study == "sensitivity":
        return [p for p in grasp["protocols"] if p in grasp["studies"]["sensitivity"]["protocols"]]
    return list(grasp["protocols"])


def _counts(grasp: dict) -> dict[str, int]:
    studies = grasp["studies"]
    counts = {
        "paper": int(grasp["trials_per_instrument"]),
        "powered": int(studies["powered"]["scenes_per_type"]),
        "sensitivity": int(studies["sensitivity"]["scenes_per_type"]),
    }
    for study, count in counts.items():
        if count < 0:
            raise ValueError(f"grasp: {study} study has {count} scenes per type; need >= 0")
    return counts


def relabel(results: list, grasp: dict) -> list:
    """The trials plus copies of the powered scenes that are also the paper row's (scene <
    ``trials_per_instrument``) and the sensitivity study's zero level, relabelled."""
    counts = _counts(grasp)
    zero = 0 in grasp["studies"]["sensitivity"]["added_angles_deg"]
    out = list(results)
    for trace, summary in results:
        if summary["study"] != "powered":
            continue
        copies = []
        if summary["scene"] < counts["paper"]:
            copies.append(SceneSpec("paper", summary["instrument"], summary["scene"], 0))
        if zero and summary["scene"] < counts["sensitivity"]:
            copies.append(SceneSpec("sensitivity", summary["instrument"], summary["scene"], 0))
        for spec in copies:
            fields = {
                "trial": spec.name(summary["protocol"]),
                "study": spec.study,
                "batch": spec.batch,
                "added_angle_deg": spec.added_angle_deg,
            }
            out.append((trace.assign(**fields), {**summary, **fields}))
    return out


def run(cfg: DictConfig) -> dict:
    """Stage entry: calibrate, run every scene under every protocol, write the outputs."""
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    seed = int(cfg.seed)
    sigma_ref = read_sigma_ref(cfg.paths.grasp_sigma)
    grasp["camera"] = camera_settings(grasp["camera"], cfg.paths.grasp_depth_model)
    gains, calibration = calibrated_sensors(grasp, seed)
    memo = Memo(cfg.paths.grasp_memo_simulate, run_scene, packages=PACKAGES)
    units = scene_units(grasp, seed, calibration, gains, sigma_ref)
    start = time.perf_counter()
    outcomes = Parallel(n_jobs=int(cfg.jobs))(
        delayed(memo)(**unit) for unit in tqdm(units, desc="grasp scenes")
    )
    wall = time.perf_counter() - start
    counts = memo.report(outcomes, log, "scenes")
    scenes = [outcome.value for outcome in outcomes]
    results = relabel([trial for scene in scenes for trial in scene], grasp)
    with atomic_path(cfg.paths.grasp_traces, directory=True) as folder:
        for trace, summary in results:
            write_trace(folder / f"{summary['trial']}.csv", trace)
    trials = pd.DataFrame([summary for _, summary in results])
    with atomic_path(cfg.paths.grasp_trials) as tmp:
        trials.to_csv(tmp, index=False, float_format="%.6g")
    simulated = float(trials["duration_s"].sum())
    metrics = {
        "trials": len(trials),
        "trials_per_study": {s: int((trials["study"] == s).sum()) for s in STUDIES},
        "sigma_ref": sigma_ref,
        "pose_call_accuracy": float((trials["pose"] == trials["true_pose"]).mean()),
        "standing_trials": int((trials["true_pose"] == "standing").sum()),
        "simulated_s": simulated,
        "calibration": calibration.to_dict(),
        "sensor_gains": gains.tolist(),
    }
    write_json(cfg.paths.grasp_simulation, metrics)
    timing = {"scenes_wall_s": wall, "simulated_s_per_wall_s": simulated / wall}
    flat = {k: v for k, v in metrics.items() if isinstance(v, int | float)}
    return {
        "metrics": flat | timing | counts,
        "artifacts": [cfg.paths.grasp_simulation, cfg.paths.grasp_trials],
    }

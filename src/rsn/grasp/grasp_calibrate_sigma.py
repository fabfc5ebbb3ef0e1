"""DVC stage ``grasp_calibrate_sigma``: the flat/standing threshold sigma_ref on rig scenes.

The paper chose sigma_ref "optimally based on a separate validation dataset". Here the
validation set is ``grasp.validation.scenes`` rig scenes drawn from their own random stream
(``rng(seed, "grasp", "validation", k)``, disjoint from the trials' scenes), half of them with a
standing target pile; the truth of each is read off the settled simulation (members' face
normals lean more than 45 degrees on average). sigma_ref is the threshold on sigma_h with the
highest accuracy (the middle of the best run of candidate thresholds).

Outputs: ``paths.grasp_validation`` (one row per scene: sigma_h, truth) and
``paths.grasp_sigma`` (``sigma_ref``, ``validation_accuracy``, counts).
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pybullet as pb
from joblib import Parallel, delayed
from omegaconf import DictConfig, OmegaConf
from tqdm import tqdm

from rsn.grasp.perception.camera import camera_view
from rsn.grasp.perception.depth_model import camera_settings
from rsn.grasp.perception.pose import estimate_pose
from rsn.grasp.sim.instruments import TYPES
from rsn.grasp.sim.piles import build_world, make_layout, pile_is_standing
from rsn.grasp.sim.world import rig_world
from rsn.io import atomic_path, write_json
from rsn.seeding import rng


def validation_scene(index: int, grasp: dict, seed: int) -> dict:
    """Settle validation scene `index` and return its ``sigma_h`` and truth."""
    stream = rng(seed, "grasp", "validation", index)
    layout = make_layout(TYPES[index % len(TYPES)], stream, standing_fraction=0.5)
    with rig_world(grasp["rig"]) as (client, params):
        bodies, _ = build_world(client, layout)
        for _ in range(int(round(grasp["settle_s"] / grasp["rig"]["time_step"]))):
            pb.stepSimulation(physicsClientId=client)
        standing = pile_is_standing(client, bodies, layout)
        members = [i for i, p in enumerate(layout.placements) if p.pile == layout.target_pile]
        depth, mask, _ = camera_view(client, bodies, members, grasp["camera"], stream)
    pose = estimate_pose(mask, depth, name=f"validation scene {index}", **grasp["pose"]["hough"])
    return {"scene": index, "sigma_h": pose.sigma_h, "standing": standing}


def choose_threshold(sigma: np.ndarray, standing: np.ndarray) -> tuple[float, float]:
    """The threshold on `sigma` that best separates `standing` (``sigma > t``) and its accuracy.

    Candidates are the midpoints between consecutive sorted values (and one below/above all);
    among the most accurate, the middle one is taken.

    Parameters
    ----------
    sigma : (N,) float
    standing : (N,) bool

    Returns
    -------
    (threshold, accuracy)
    """
    sigma = np.asarray(sigma, dtype=float)
    standing = np.asarray(standing, dtype=bool)
    if sigma.size == 0:
        raise ValueError("choose_threshold: no validation scenes")
    values = np.unique(sigma)
    candidates = np.concatenate(
        [[values[0] - 1e-6], (values[:-1] + values[1:]) / 2, [values[-1] + 1e-6]]
    )
    accuracy = np.array([np.mean((sigma > t) == standing) for t in candidates])
    best = np.flatnonzero(accuracy == accuracy.max())
    return float(candidates[best[len(best) // 2]]), float(accuracy.max())


def calibrate(grasp: dict, *, seed: int, jobs: int) -> tuple[float, float, pd.DataFrame]:
    """sigma_ref on the validation scenes seen by ``grasp["camera"]`` (settled as
    :func:`camera_settings` returns it).

    Returns
    -------
    (sigma_ref, validation accuracy, table)
        The table has one row per scene: ``scene``, ``sigma_h``, ``standing``,
        ``called_standing``.
    """
    scenes = int(grasp["validation"]["scenes"])
    if scenes < 2:
        raise ValueError(f"grasp.validation.scenes = {scenes}: need at least 2 validation scenes")
    rows = Parallel(n_jobs=jobs)(
        delayed(validation_scene)(k, grasp, seed)
        for k in tqdm(range(scenes), desc=f"sigma_ref scenes ({grasp['camera']['model']})")
    )
    table = pd.DataFrame(rows)
    sigma_ref, accuracy = choose_threshold(
        table["sigma_h"].to_numpy(), table["standing"].to_numpy()
    )
    table["called_standing"] = table["sigma_h"] > sigma_ref
    return sigma_ref, accuracy, table


def run(cfg: DictConfig) -> dict:
    """Stage entry: simulate the validation scenes, choose sigma_ref, write the outputs."""
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    grasp["camera"] = camera_settings(grasp["camera"], cfg.paths.grasp_depth_model)
    sigma_ref, accuracy, table = calibrate(grasp, seed=int(cfg.seed), jobs=int(cfg.jobs))
    with atomic_path(cfg.paths.grasp_validation) as tmp:
        table.to_csv(tmp, index=False)
    metrics = {
        "sigma_ref": sigma_ref,
        "validation_accuracy": accuracy,
        "scenes": len(table),
        "standing_scenes": int(table["standing"].sum()),
        "flat_scenes": int((~table["standing"]).sum()),
    }
    write_json(cfg.paths.grasp_sigma, metrics)
    return {"metrics": metrics, "artifacts": [cfg.paths.grasp_sigma, cfg.paths.grasp_validation]}

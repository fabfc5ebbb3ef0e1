"""DVC stage ``grasp_pose_figure``: Figure 6 on a real dataset image, and pose on every real pile.

Reads the segmentation store (``paths.segmentation_set``: fields ``color``, ``depth``,
``pile``). Figure 6 is drawn for the unrotated frame of original ``grasp.figure.original``,
pile ``grasp.figure.pile`` (the k-th LabelMe object), with the Hough vote on the colour
image's edges. Every ground-truth pile of every unrotated frame is run through the pose
estimate as well: the sigma_h distribution and the share called standing at the rig's sigma_ref
(``paths.grasp_pose``).

The dataset has no flat/standing truth, so a seeded sample of its piles was labelled by eye
(``paths.grasp_pile_labels``; how: ``labels/README.md`` and :mod:`rsn.grasp.figures.pile_sheets`).
``pose_real`` is the call's accuracy on them (Wilson interval) at this camera's sigma_ref and,
for comparison, at the ideal camera's (re-chosen here on the same validation scenes,
:func:`rsn.grasp.grasp_calibrate_sigma.calibrate`), with the area under the ROC curve of sigma_h
against the labels: how well any threshold could call the real piles.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
from omegaconf import DictConfig, OmegaConf
from sklearn.metrics import roc_auc_score

from rsn.grasp.analysis.sigma_ref import read_sigma_ref
from rsn.grasp.figures.grasping import pose_figure
from rsn.grasp.grasp_calibrate_sigma import calibrate
from rsn.grasp.perception.pose import estimate_pose
from rsn.imagestore import ImageStore
from rsn.io import write_json
from rsn.stats import wilson_interval

LABEL_COLUMNS = ("original", "pile", "standing", "certain")


def run(cfg: DictConfig) -> dict:
    """Stage entry: Figure 6 and the real piles' sigma_h."""
    hough = OmegaConf.to_container(cfg.grasp.pose.hough, resolve=True)
    sigma_ref = read_sigma_ref(cfg.paths.grasp_sigma)
    store = ImageStore(cfg.paths.segmentation_set)
    frames = store.index[store.index["angle"] == 0]
    wanted = int(cfg.grasp.figure.original)
    if wanted not in set(frames["original"]):
        raise ValueError(
            f"{store.path}: original {wanted} (grasp.figure.original) has no unrotated frame; "
            f"present: {sorted(frames['original'])[:10]}..."
        )
    sigmas, per_pile = [], []
    figure_path = Path(cfg.paths.grasp_figures) / "fig6_pose.png"
    for sample, original in zip(frames["sample"], frames["original"], strict=True):
        piles = store.get(int(sample), "pile")
        color, depth = store.get(int(sample), "color"), store.get(int(sample), "depth")
        for k in np.unique(piles[piles > 0]):
            mask = piles == k
            name = f"{store.path} original {original} pile {k}"
            pose = estimate_pose(mask, depth, image=color, name=name, **hough)
            sigmas.append(pose.sigma_h)
            per_pile.append({"original": int(original), "pile": int(k), "sigma_h": pose.sigma_h})
            if int(original) == wanted and int(k) == int(cfg.grasp.figure.pile):
                pose_figure(
                    figure_path,
                    color,
                    depth,
                    mask,
                    pose,
                    sigma_ref=sigma_ref,
                    title=f"Figure 6: original {original}, pile {k} (real Kinect data)",
                )
    if not figure_path.is_file():
        raise ValueError(f"{store.path}: original {wanted} has no pile {cfg.grasp.figure.pile}")
    sigmas = np.array(sigmas)
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    ideal_sigma_ref = (
        sigma_ref
        if grasp["camera"]["model"] == "ideal"
        else calibrate(
            {**grasp, "camera": {**grasp["camera"], "model": "ideal"}},
            seed=int(cfg.seed),
            jobs=int(cfg.jobs),
        )[0]
    )
    labels = read_labels(cfg.paths.grasp_pile_labels, pd.DataFrame(per_pile))
    metrics = {
        "piles": int(len(sigmas)),
        "frames": int(len(frames)),
        "sigma_h_median": float(np.median(sigmas)),
        "sigma_h_p10": float(np.percentile(sigmas, 10)),
        "sigma_h_p90": float(np.percentile(sigmas, 90)),
        "sigma_ref": sigma_ref,
        "called_standing_share": float(np.mean(sigmas > sigma_ref)),
        "pose_real": pose_accuracy(
            labels,
            sigma_ref=sigma_ref,
            ideal_sigma_ref=ideal_sigma_ref,
            camera=grasp["camera"]["model"],
        ),
    }
    write_json(cfg.paths.grasp_pose, {**metrics, "per_pile": per_pile})
    return {"metrics": metrics, "artifacts": [str(figure_path), cfg.paths.grasp_pose]}


def read_labels(path: str | Path, piles: pd.DataFrame) -> pd.DataFrame:
    """The hand labels at `path` joined to the real piles' ``sigma_h`` (`piles`).

    Labels of originals that `piles` does not hold at all (a profile's subset of the dataset,
    ``augment.segmentation.originals``) are left out; the rest must match a pile.

    Raises
    ------
    ValueError
        Naming `path` and the row: a missing file or column, a 0/1 column holding anything
        else, a pile listed twice, one its original's unrotated frame does not have, or no label
        left at all.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: missing (the hand-labelled real piles, labels/README.md)")
    labels = pd.read_csv(path)
    missing = [c for c in LABEL_COLUMNS if c not in labels]
    if missing:
        raise ValueError(f"{path}: no column {missing[0]!r}; need {', '.join(LABEL_COLUMNS)}")
    for column in ("standing", "certain"):
        bad = ~pd.to_numeric(labels[column], errors="coerce").isin([0, 1])
        if bad.any():
            row = int(np.flatnonzero(bad)[0])
            raise ValueError(
                f"{path} row {row + 2}: {column}={labels[column].tolist()[row]!r}: must be 0 or 1"
            )
    twice = labels.duplicated(["original", "pile"])
    if twice.any():
        row = int(np.flatnonzero(twice)[0])
        raise ValueError(f"{path} row {row + 2}: pile listed twice")
    inside = labels["original"].isin(set(piles["original"]))
    if not inside.any():
        raise ValueError(f"{path}: no label of an original in the segmentation set")
    # The file's row numbers (header = row 1) survive the merge for the error line.
    rows = np.flatnonzero(inside) + 2
    joined = labels[inside].merge(piles, on=["original", "pile"], how="left")
    unknown = joined["sigma_h"].isna()
    if unknown.any():
        at = int(np.flatnonzero(unknown)[0])
        raise ValueError(
            f"{path} row {rows[at]}: original {joined['original'].iloc[at]} has no pile "
            f"{joined['pile'].iloc[at]} in the unrotated frames"
        )
    return joined.astype({"standing": int, "certain": int}).astype(
        {"standing": bool, "certain": bool}
    )


def pose_accuracy(
    labels: pd.DataFrame, *, sigma_ref: float, ideal_sigma_ref: float, camera: str
) -> dict:
    """The flat/standing call (``sigma_h > sigma_ref``) against the hand labels.

    Parameters
    ----------
    labels : DataFrame
        :func:`read_labels`' table (``sigma_h``, ``standing``, ``certain``).
    sigma_ref, ideal_sigma_ref : float, keyword-only
        The thresholds chosen on the rig's validation scenes under this camera and the ideal one.

    Returns
    -------
    dict
        ``n``, ``standing``, ``flat``, ``certain``, ``auc``, and for ``camera`` (the
        configured one, its ``model`` named) and ``ideal``: ``sigma_ref``, ``accuracy``, its
        95 % Wilson ``interval``, ``called_standing`` and ``accuracy_certain`` (on the labels
        marked certain). Under the ideal camera the two are the same.
    """
    standing = labels["standing"].to_numpy()
    certain = labels["certain"].to_numpy()
    n = len(labels)

    def judged(threshold: float) -> dict:
        right = (labels["sigma_h"].to_numpy() > threshold) == standing
        low, high = wilson_interval(int(right.sum()), n)
        return {
            "sigma_ref": float(threshold),
            "accuracy": float(right.mean()),
            "interval": {"low": low, "high": high},
            "called_standing": int((labels["sigma_h"].to_numpy() > threshold).sum()),
            "accuracy_certain": float(right[certain].mean()),
        }

    two_classes = 0 < standing.sum() < n
    return {
        "n": n,
        "standing": int(standing.sum()),
        "flat": int(n - standing.sum()),
        "certain": int(certain.sum()),
        "auc": float(roc_auc_score(standing, labels["sigma_h"])) if two_classes else None,
        "camera": {"model": camera, **judged(sigma_ref)},
        "ideal": judged(ideal_sigma_ref),
    }

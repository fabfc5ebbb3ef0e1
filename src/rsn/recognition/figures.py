"""Figures of the recognition stages: Figure 10's steps, Figure 14's bars, the confusion matrix."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import cv2
import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from rsn.io import atomic_path  # noqa: E402
from rsn.recognition.background import empty_pad_frame, fit_background, foreground_mask  # noqa: E402
from rsn.recognition.roi import NoForegroundError, extract_roi  # noqa: E402

_FEATURE_LABELS = {"hog": "HOG", "efd": "EFD", "roi_hog": "ROI-HOG"}


def _save(figure: plt.Figure, path: Path) -> Path:
    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=120, bbox_inches="tight", format="png")
    plt.close(figure)
    return Path(path)


def figure10_panel(
    examples: Sequence[tuple[str, np.ndarray]], params: Mapping[str, Any], path: Path
) -> Path:
    """Figure 10's steps for each ``(class name, BGR image)`` of `examples`, one row each.

    Columns: the frame ``I_t``; the empty-pad frame reconstructed from its border ring; the
    foreground mask ``M``; the contour with the fitted major axis; ``R`` (upright, handle down).
    `params` is ``cfg.recognition``.
    """
    background, roi_params = params["background"], params["roi"]
    titles = ["I_t", "empty pad (from ring)", "foreground M", "contour + major axis", "R"]
    figure, axes = plt.subplots(
        len(examples), len(titles), figsize=(2.6 * len(titles), 2.2 * len(examples)), squeeze=False
    )
    ring = {"ring_px": background["ring_px"], "inset_px": background["inset_px"]}
    for row, (name, image) in enumerate(examples):
        frame, _ = empty_pad_frame(image, **ring)
        model = fit_background(image, **ring, var_threshold=background["var_threshold"])
        mask = foreground_mask(model, image, smooth_px=background["smooth_px"])
        panels: list[np.ndarray | None] = [image, frame, mask, None, None]
        try:
            roi = extract_roi(image, mask, **dict(roi_params))
        except NoForegroundError:
            roi = None
        if roi is not None:
            outline = image.copy()
            cv2.drawContours(outline, [roi.contour.reshape(-1, 1, 2)], -1, (0, 255, 0), 1)
            vx, vy, cx, cy = cv2.fitLine(
                roi.contour.astype(np.float32), cv2.DIST_L2, 0, 0.01, 0.01
            ).ravel()
            reach = max(image.shape[:2])
            start = (int(cx - reach * vx), int(cy - reach * vy))
            end = (int(cx + reach * vx), int(cy + reach * vy))
            cv2.line(outline, start, end, (255, 0, 0), 1)
            panels[3], panels[4] = outline, roi.image
        for column, (axis, panel) in enumerate(zip(axes[row], panels, strict=True)):
            axis.set_xticks([])
            axis.set_yticks([])
            if row == 0:
                axis.set_title(titles[column], fontsize=9)
            if column == 0:
                axis.set_ylabel(name, fontsize=9)
            if panel is None:
                axis.text(0.5, 0.5, "no foreground", ha="center", va="center")
            elif panel.ndim == 2:
                axis.imshow(panel, cmap="gray")
            else:
                axis.imshow(panel[..., ::-1])
    figure.suptitle("Instrument recognition: foreground, contour, major axis, ROI (cf. Fig. 10)")
    return _save(figure, path)


def figure14_bars(summary: Mapping[str, Any], classifiers: Sequence[str], path: Path) -> Path:
    """Figure 14: accuracy per classifier (mean, error bar = std over folds) for each feature,
    then the average and the maximum over the classifiers."""
    accuracy, per_feature = summary["accuracy"], summary["per_feature"]
    features = sorted(accuracy, key=lambda f: list(_FEATURE_LABELS).index(f))
    groups = [*classifiers, "average", "maximum"]
    width = 0.8 / len(features)
    figure, axis = plt.subplots(figsize=(10, 4))
    x = np.arange(len(groups))
    for k, feature in enumerate(features):
        means = [accuracy[feature][c]["mean"] for c in classifiers]
        stds = [accuracy[feature][c]["std"] for c in classifiers]
        means += [per_feature[feature]["average"], per_feature[feature]["maximum"]]
        stds += [np.nan, np.nan]  # no spread over folds for a summary over classifiers
        axis.bar(
            x + (k - (len(features) - 1) / 2) * width,
            means,
            width,
            yerr=stds,
            capsize=2,
            label=_FEATURE_LABELS.get(feature, feature),
        )
    axis.set_xticks(x, [g.replace("_", " ") for g in groups])
    axis.set_ylim(0, 1)
    axis.set_ylabel("accuracy (grouped 5-fold CV)")
    axis.legend(loc="upper left", bbox_to_anchor=(1.0, 1.0))
    axis.grid(axis="y", alpha=0.3)
    best = summary["best"]
    feature = _FEATURE_LABELS.get(best["feature"], best["feature"])
    classifier = best["classifier"].replace("_", " ")
    axis.set_title(
        f"best: {feature} + {classifier} = {best['mean']:.3f} (paper: ROI-HOG + RBF SVM 0.948)"
    )
    return _save(figure, path)


def confusion_figure(
    matrix: np.ndarray, class_names: Sequence[str], title: str, path: Path
) -> Path:
    """The ``(C, C + 1)`` confusion counts (last column: no instrument found) as a heat map."""
    figure, axis = plt.subplots(figsize=(6, 5))
    axis.imshow(matrix, cmap="Blues")
    columns = [*class_names, "not found"]
    axis.set_xticks(range(len(columns)), columns, rotation=45, ha="right")
    axis.set_yticks(range(len(class_names)), class_names)
    for (i, j), count in np.ndenumerate(matrix):
        colour = "white" if count > matrix.max() / 2 else "black"
        axis.text(j, i, str(count), ha="center", va="center", color=colour, fontsize=8)
    axis.set_xlabel("predicted")
    axis.set_ylabel("true")
    axis.set_title(title)
    return _save(figure, path)

"""Figures 6 (pose estimation), 8 (a reactive-grasping force trace) and 13 (success rates)."""

from __future__ import annotations

import os

import cv2
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from rsn.grasp.instruments import TYPES  # noqa: E402
from rsn.grasp.pose import PoseEstimate  # noqa: E402
from rsn.grasp.traces import NORMALISED  # noqa: E402
from rsn.io import atomic_path  # noqa: E402

SENSOR_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:orange")


def _save(figure, path: str | os.PathLike) -> None:
    with atomic_path(path) as tmp:
        figure.savefig(tmp, dpi=130, format="png")
    plt.close(figure)


def pose_figure(
    path: str | os.PathLike,
    color: np.ndarray,
    depth: np.ndarray,
    mask: np.ndarray,
    pose: PoseEstimate,
    *,
    sigma_ref: float,
    title: str,
) -> None:
    """Figure 6 (a-e): mask, colour and depth of the pile, Hough lines and scan line, profile.

    Parameters
    ----------
    color : (H, W, 3) uint8 BGR
    depth : (H, W) uint8
    mask : (H, W) bool
    pose : PoseEstimate
    """
    mask = np.asarray(mask, bool)
    rows, cols = np.nonzero(mask)
    pad = 15
    top, bottom = max(rows.min() - pad, 0), min(rows.max() + pad + 1, mask.shape[0])
    left, right = max(cols.min() - pad, 0), min(cols.max() + pad + 1, mask.shape[1])
    rgb = cv2.cvtColor(np.ascontiguousarray(color), cv2.COLOR_BGR2RGB)
    overlay = rgb.copy()
    for x1, y1, x2, y2 in pose.lines:
        cv2.line(overlay, (int(x1), int(y1)), (int(x2), int(y2)), (255, 0, 0), 1)
    start, end = np.round(pose.chord[[0, -1]]).astype(int)
    cv2.line(overlay, tuple(map(int, start)), tuple(map(int, end)), (0, 90, 255), 2)
    cv2.circle(overlay, tuple(map(int, np.round(pose.grasp_point))), 5, (255, 200, 0), -1)
    crop = (slice(top, bottom), slice(left, right))
    figure, axes = plt.subplots(1, 5, figsize=(17, 3.6))
    panels = [
        (mask[crop], "gray", "(a) pile mask"),
        (np.where(mask[..., None], rgb, 0)[crop], None, "(b) colour"),
        (np.where(mask, depth, 0)[crop], "gray", "(c) depth"),
        (overlay[crop], None, "(d) Hough lines, scan line, grasp point"),
    ]
    for axis, (image, cmap, label) in zip(axes[:4], panels, strict=True):
        axis.imshow(image, cmap=cmap)
        axis.set_title(label, fontsize=9)
        axis.axis("off")
    axes[4].plot(pose.profile_offset, pose.profile, color="tab:blue")
    axes[4].set_xlabel("distance from grasp point (px)")
    axes[4].set_ylabel("normalised height (depth / 255)")
    call = "standing" if pose.standing(sigma_ref) else "flat"
    axes[4].set_title(
        f"(e) sigma_h {pose.sigma_h:.4f}: {call} (sigma_ref {sigma_ref:.4f})", fontsize=9
    )
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    _save(figure, path)


def trace_figure(path: str | os.PathLike, trace: pd.DataFrame, peaks: np.ndarray) -> None:
    """Figure 8: the four normalised forces of one trial against time, contact peaks marked."""
    figure, axis = plt.subplots(figsize=(8, 3.8))
    time = trace["time_s"].to_numpy()
    for column, colour in zip(NORMALISED, SENSOR_COLOURS, strict=True):
        axis.plot(time, trace[column], color=colour, label=column.replace("f_", "F_"), lw=1.3)
    total = trace[list(NORMALISED)].to_numpy().sum(axis=1)
    axis.plot(time, total / 4, color="black", lw=0.8, ls="--", label="mean")
    for k, row in enumerate(peaks):
        axis.axvline(time[row], color="grey", lw=0.7, ls=":")
        axis.annotate(
            f"contact {k + 1}", (time[row], 1.02 + 0.04 * (k % 2)), fontsize=7, ha="center"
        )
    phases = trace["phase"].to_numpy()
    changes = np.flatnonzero(phases[1:] != phases[:-1]) + 1
    for begin, stop in zip(np.r_[0, changes], np.r_[changes, len(phases)], strict=True):
        if phases[begin] in ("grasp", "lift"):
            axis.axvspan(
                time[begin], time[min(stop, len(time) - 1)], color="tab:purple", alpha=0.08
            )
    axis.set_ylim(-0.02, 1.12)
    axis.set_xlabel("time (s)")
    axis.set_ylabel("normalised force (eq. 6)")
    picked = int(trace["n_picked"].iloc[0])
    axis.set_title(
        f"{trace['trial'].iloc[0]}: {len(peaks)} contact peak(s), {picked} picked", fontsize=10
    )
    axis.legend(fontsize=7, ncol=5, loc="upper right", bbox_to_anchor=(1.0, -0.16))
    figure.tight_layout()
    _save(figure, path)


def success_figure(path: str | os.PathLike, per_instrument: pd.DataFrame) -> None:
    """Figure 13: per-instrument success rates (bars) and false-alarm rates (dots), RG vs OLG.

    Parameters
    ----------
    per_instrument : pandas.DataFrame
        Columns instrument, protocol, success_rate, false_alarm_rate.
    """
    present = set(per_instrument["instrument"])
    instruments = [t for t in TYPES if t in present] + sorted(present - set(TYPES))
    x = np.arange(len(instruments))
    figure, axis = plt.subplots(figsize=(7.5, 3.8))
    for offset, (protocol, colour) in zip(
        (-0.2, 0.2), (("rg", "tab:blue"), ("olg", "tab:gray")), strict=True
    ):
        rows = per_instrument[per_instrument["protocol"] == protocol].set_index("instrument")
        if rows.empty:
            continue
        rows = rows.reindex(instruments)
        axis.bar(
            x + offset,
            rows["success_rate"],
            width=0.38,
            color=colour,
            label=f"{protocol.upper()} success",
        )
        axis.plot(
            x + offset,
            rows["false_alarm_rate"],
            "v",
            color="tab:red",
            ms=6,
            label="false alarms (share of successes)" if protocol == "rg" else None,
        )
    axis.set_xticks(x, instruments)
    axis.set_ylim(0, 1.05)
    axis.set_ylabel("rate")
    axis.set_title("Picking success rate, reactive (RG) vs open-loop (OLG) grasping", fontsize=10)
    axis.legend(fontsize=8, loc="lower right")
    figure.tight_layout()
    _save(figure, path)

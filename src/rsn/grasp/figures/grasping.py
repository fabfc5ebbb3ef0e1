"""The grasping figures: 6 (pose estimation), 8 (a reactive pick's force trace), 13 (success
per instrument with intervals), the sensing bench and the sensitivity curve."""

from __future__ import annotations

import os
from collections.abc import Sequence

import cv2
import numpy as np
import pandas as pd

from rsn.figures import new_figure, save_figure
from rsn.grasp.analysis.traces import NORMALISED
from rsn.grasp.perception.pose import PoseEstimate
from rsn.grasp.sim.instruments import TYPES

SENSOR_COLOURS = ("tab:red", "tab:blue", "tab:green", "tab:orange")
PROTOCOL_STYLE = {"rg": ("RG", "tab:blue"), "olg": ("OLG", "tab:gray")}
# Figure 13 also shows the adaptive controller (rsn.grasp.control.adaptive) when the run has it.
SUCCESS_STYLE = {**PROTOCOL_STYLE, "arg": ("ARG", "tab:green")}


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
    figure, axes = new_figure(1, 5, figsize=(17, 3.6))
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
    save_figure(figure, path)


def trace_figure(path: str | os.PathLike, trace: pd.DataFrame, peaks: np.ndarray) -> None:
    """Figure 8: the four normalised forces of one trial against time, contact peaks marked."""
    figure, axis = new_figure(figsize=(8, 3.8))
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
    save_figure(figure, path)


def success_figure(path: str | os.PathLike, per_instrument: pd.DataFrame) -> None:
    """Figure 13: per-instrument success (bars, Wilson 95 % intervals) and false alarms per
    success (dots), RG against OLG (and the adaptive ARG where it ran), one panel per study.

    Parameters
    ----------
    per_instrument : pandas.DataFrame
        Columns study, instrument, protocol, trials, success_rate, success_low, success_high,
        false_alarm_rate.
    """
    studies = list(dict.fromkeys(per_instrument["study"]))
    figure, axes = new_figure(1, len(studies), figsize=(7.5 * len(studies), 3.8), squeeze=False)
    for axis, study in zip(axes[0], studies, strict=True):
        rows = per_instrument[per_instrument["study"] == study]
        present = set(rows["instrument"])
        instruments = [t for t in TYPES if t in present] + sorted(present - set(TYPES))
        x = np.arange(len(instruments))
        styles = {p: style for p, style in SUCCESS_STYLE.items() if p in set(rows["protocol"])}
        width = 0.8 / max(1, len(styles))
        offsets = (np.arange(len(styles)) - (len(styles) - 1) / 2) * width
        for offset, (protocol, (name, colour)) in zip(offsets, styles.items(), strict=True):
            block = rows[rows["protocol"] == protocol].set_index("instrument").reindex(instruments)
            if block["success_rate"].isna().all():
                continue
            rate = block["success_rate"].to_numpy(float)
            errors = [rate - block["success_low"], block["success_high"] - rate]
            axis.bar(x + offset, rate, width=width * 0.95, color=colour, label=f"{name} success")
            axis.errorbar(x + offset, rate, yerr=errors, fmt="none", ecolor="black", capsize=3)
            axis.plot(
                x + offset,
                block["false_alarm_rate"],
                "v",
                color="tab:red",
                ms=6,
                label="false alarms per success" if protocol == "rg" else None,
            )
        trials = int(rows["trials"].max())
        axis.set_xticks(x, instruments)
        axis.set_ylim(0, 1.22)
        axis.set_ylabel("rate")
        axis.set_title(f"{study} study (up to {trials} picks per type and protocol)", fontsize=10)
        axis.legend(fontsize=8, loc="upper center", ncol=3)
    names = ", ".join(
        f"{SUCCESS_STYLE[p][0]}" for p in SUCCESS_STYLE if p in set(per_instrument["protocol"])
    )
    figure.suptitle(f"Picking success per instrument: {names}", fontsize=10)
    save_figure(figure, path)


def sensing_figure(
    path: str | os.PathLike, bench: pd.DataFrame | None, *, max_tilt_deg: float
) -> None:
    """The sensing bench: the tilt the forces give against the true tilt, per surface.

    Parameters
    ----------
    bench : pandas.DataFrame or None
        Columns surface, true_tilt_deg, estimated_tilt_deg (one row per probe); None when the
        run has no bench (a robot's logs): the figure says so.
    max_tilt_deg : float, keyword-only
        The headline's range (shaded beyond it).
    """
    figure, axis = new_figure(figsize=(5.5, 5))
    if bench is None:
        _not_measured(figure, axis, path, "no sensing bench in this run")
        return
    for surface, probes in bench.groupby("surface", sort=True):
        axis.plot(
            probes["true_tilt_deg"],
            probes["estimated_tilt_deg"],
            "o",
            ms=4,
            alpha=0.7,
            label=surface,
        )
    top = float(max(bench["true_tilt_deg"].max(), bench["estimated_tilt_deg"].max())) * 1.05
    axis.plot([0, top], [0, top], color="black", lw=0.8, ls="--", label="estimate = truth")
    axis.axvspan(max_tilt_deg, top, color="grey", alpha=0.12, label="beyond the headline range")
    axis.set_xlim(0, top)
    axis.set_ylim(0, top)
    axis.set_xlabel("true face-to-surface tilt (deg)")
    axis.set_ylabel("tilt estimated from the forces (deg)")
    axis.set_title("Sensing bench: force-estimated tilt against truth", fontsize=10)
    axis.legend(fontsize=7)
    save_figure(figure, path)


def sensitivity_figure(
    path: str | os.PathLike,
    curve: Sequence[dict],
    dose: dict | None = None,
    *,
    paper: dict | None = None,
) -> None:
    """Success of RG and OLG against the orientation error added to the pose, with Wilson
    95 % intervals, the fitted logistic curves and the paper's two rates.

    Parameters
    ----------
    curve : sequence of dict
        :func:`rsn.grasp.analysis.comparison.sensitivity_curve` entries; empty when the run has no
        sensitivity study (the figure says so).
    dose : dict or None
        :func:`rsn.grasp.analysis.comparison.dose_response`: its curves are drawn, and where OLG's
        falls to the paper's rate.
    paper : dict or None, keyword-only
        ``{"rg": rate, "olg": rate}``: the paper's rates, drawn as horizontal lines (it added
        no error: they are what its robot's own pose error gave).
    """
    figure, axis = new_figure(figsize=(6.5, 4.2))
    if not curve:
        _not_measured(figure, axis, path, "no sensitivity study in this run")
        return
    angles = np.array([level["added_angle_deg"] for level in curve])
    grid = np.linspace(0, angles.max(), 100)
    for shift, (protocol, (name, colour)) in zip(
        (-0.15, 0.15), PROTOCOL_STYLE.items(), strict=True
    ):
        rate = np.array([np.nan if p["rate"] is None else p["rate"] for p in _of(curve, protocol)])
        low, high = (
            np.array([np.nan if p["ci"] is None else p["ci"][end] for p in _of(curve, protocol)])
            for end in ("low", "high")
        )
        axis.errorbar(
            angles + shift,
            rate,
            yerr=[rate - low, high - rate],
            fmt="o",
            color=colour,
            capsize=3,
            label=name,
        )
        if dose is not None:
            a, b = dose[protocol]["intercept"], dose[protocol]["slope"]
            axis.plot(grid, 1 / (1 + np.exp(-(a + b * grid))), "-", color=colour, lw=1)
        if paper is not None and protocol in paper:
            axis.axhline(paper[protocol], color=colour, ls=":", lw=1)
            axis.text(
                grid[-1],
                paper[protocol],
                f" paper {protocol.upper()}",
                color=colour,
                fontsize=7,
                va="center",
                ha="left",
            )
    if dose is not None and dose.get("olg_error_at_paper_rate") is not None:
        axis.axvline(dose["olg_error_at_paper_rate"], color="grey", ls="--", lw=0.8)
    pairs = ", ".join(str(level["n_per_protocol"]) for level in curve)
    axis.set_xticks(angles)
    axis.set_ylim(0, 1.05)
    axis.set_xlabel("orientation error added to the pose estimate (deg)")
    axis.set_ylabel("pick success rate")
    axis.set_title(f"Dose-response to orientation error (scenes per level: {pairs})", fontsize=10)
    axis.legend(fontsize=8, loc="lower left")
    save_figure(figure, path)


def _of(curve: Sequence[dict], protocol: str) -> list[dict]:
    return [level[protocol] for level in curve]


def _not_measured(figure, axis, path: str | os.PathLike, text: str) -> None:
    # The figure is a declared output: a run without its data still writes it, saying why.
    axis.text(0.5, 0.5, text, ha="center", va="center", fontsize=11)
    axis.axis("off")
    save_figure(figure, path)

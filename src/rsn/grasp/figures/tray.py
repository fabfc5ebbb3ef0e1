"""The tray study's figures: the tray as the rig camera sees it while it is cleared, and the
instruments remaining against attempts.

* ``tray_snapshots.png``: one row per protocol, the camera's overview height image of one tray
  (the same tray for every protocol) before the first attempt, every few attempts, and at the end.
* ``tray_remaining.png``: instruments left on the tray after each attempt, the mean over trays
  per protocol with a band from the 10th to the 90th percentile of trays (a tray that stopped,
  emptied or out of budget, keeps its last count).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pandas as pd

from rsn.figures import new_figure, save_figure

SNAPSHOTS = "tray_snapshots.png"
REMAINING = "tray_remaining.png"
BAND = (10, 90)


def snapshot_figure(
    snapshots: dict[str, list[tuple[int, np.ndarray]]], folder: str | os.PathLike, *, tray: int
) -> Path:
    """Draw ``{protocol: [(attempts made, height (H, W) m), ...]}`` to ``folder/SNAPSHOTS``."""
    if not snapshots:
        raise ValueError(f"tray {tray}: no snapshots to draw (grasp.tray.snapshot_every >= 1?)")
    columns = max(len(s) for s in snapshots.values())
    figure, axes = new_figure(
        len(snapshots), columns, figsize=(2.2 * columns, 1.9 * len(snapshots)), squeeze=False
    )
    top = max(float(h.max()) for s in snapshots.values() for _, h in s) * 1000
    for row, (protocol, shots) in enumerate(snapshots.items()):
        for column in range(columns):
            ax = axes[row, column]
            ax.set_axis_off()
            if column >= len(shots):
                continue
            made, height = shots[column]
            image = ax.imshow(height * 1000, cmap="viridis", vmin=0, vmax=max(top, 1e-3))
            ax.set_title(f"{protocol}: {made} attempts", fontsize=8)
    figure.colorbar(image, ax=axes, shrink=0.6, label="height above tray (mm)")
    figure.suptitle(f"Tray {tray} cleared under each protocol (rig camera, top view)")
    return save_figure(figure, Path(folder) / SNAPSHOTS)


def remaining_curves(attempts: pd.DataFrame, *, instruments: int) -> dict[str, np.ndarray]:
    """Per protocol, instruments left ``(trays, budget + 1)`` after 0, 1, ... attempts."""
    curves = {}
    length = int(attempts["attempt"].max()) + 2
    for protocol, log in attempts.groupby("protocol", sort=False):
        rows = []
        for _, tray in log.sort_values("attempt").groupby("tray"):
            left = [instruments, *tray["left_after"].tolist()]
            rows.append(left + [left[-1]] * (length - len(left)))
        curves[str(protocol)] = np.array(rows, dtype=float)
    return curves


def remaining_figure(
    attempts: pd.DataFrame, folder: str | os.PathLike, *, instruments: int
) -> Path:
    """Draw the remaining-instruments curves (module doc) to ``folder/REMAINING``."""
    figure, ax = new_figure(figsize=(6.0, 3.8))
    for protocol, curve in remaining_curves(attempts, instruments=instruments).items():
        x = np.arange(curve.shape[1])
        low, high = np.percentile(curve, BAND, axis=0)
        (line,) = ax.plot(x, curve.mean(axis=0), label=f"{protocol} ({len(curve)} trays)")
        ax.fill_between(x, low, high, color=line.get_color(), alpha=0.2, linewidth=0)
    ax.set_xlabel("attempts")
    ax.set_ylabel("instruments left on the tray")
    ax.set_title(f"Clearing the tray: mean, band {BAND[0]}th-{BAND[1]}th percentile of trays")
    ax.set_ylim(0, instruments + 1)
    ax.legend()
    return save_figure(figure, Path(folder) / REMAINING)

"""The claims figure (``paths.claims_figure``, written by stage ``claims``): every *level* claim,
one row each, our number against the paper's.

A level claim compares one number of ours with one number of the paper
(:func:`rsn.report.verdicts.level_verdict`); orderings and mechanisms have no single pair of
numbers and are not drawn. Each row shows the paper's number as an open diamond and ours as a
point with its 95% interval as an error bar, coloured by the claim's verdict; a claim without an
interval has no bar, one whose number was not measured has no point. Rows are labelled with the
claim's ``short`` name in ``conf/report/claims.yaml`` (its ``id`` when it has none), in the
claims' order, top to bottom.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from rsn.figures import new_figure, save_figure
from rsn.report.verdicts import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED

COLOURS = {REPRODUCED: "#2ca02c", NOT_REPRODUCED: "#d62728", INCONCLUSIVE: "#e69f00"}
PAPER_STYLE = {"marker": "D", "markersize": 7, "markerfacecolor": "none", "color": "#222222"}


def level_rows(rows: list[Mapping[str, Any]]) -> list[Mapping[str, Any]]:
    """The level claims among `rows` (``claims.json``'s rows), in their order."""
    return [row for row in rows if row["kind"] == "level"]


def draw(rows: list[Mapping[str, Any]], names: Mapping[str, str] | None = None) -> Figure:
    """The figure of the level claims among `rows`.

    Parameters
    ----------
    rows : list of mapping
        ``claims.json``'s rows (``id``, ``kind``, ``paper``, ``ours``, ``interval``,
        ``verdict``); rows of other kinds are skipped.
    names : mapping, optional
        Claim id to its short name (the label of its row); the id when missing.
    """
    levels = level_rows(rows)
    names = names or {}
    figure, axes = new_figure(figsize=(7.5, 1.4 + 0.42 * max(len(levels), 1)))
    for y, row in enumerate(levels):
        colour = COLOURS.get(row["verdict"], "#777777")
        if row["paper"] is not None:
            axes.plot([row["paper"]], [y], linestyle="none", zorder=5, **PAPER_STYLE)
        if row["ours"] is None:
            continue
        if row["interval"]:
            low, high = row["interval"]
            axes.errorbar(
                [row["ours"]],
                [y],
                xerr=[[row["ours"] - low], [high - row["ours"]]],
                fmt="o",
                color=colour,
                capsize=4,
                markersize=6,
                zorder=4,
            )
        else:
            axes.plot([row["ours"]], [y], "o", color=colour, markersize=6, zorder=4)
    axes.set_yticks(range(len(levels)), [names.get(row["id"], row["id"]) for row in levels])
    axes.set_ylim(max(len(levels), 1) - 0.5, -0.5)  # the first claim on top
    axes.grid(axis="x", color="#dddddd", linewidth=0.8)
    axes.set_axisbelow(True)
    axes.set_xlabel("value (rate, share, max F1 or accuracy)")
    axes.set_title("Level claims: ours with its 95% interval against the paper's number")
    handles = [
        Line2D([], [], linestyle="none", label="paper", **PAPER_STYLE),
        *(
            Line2D([], [], linestyle="none", marker="o", color=colour, label=f"ours: {verdict}")
            for verdict, colour in COLOURS.items()
        ),
    ]
    figure.set_layout_engine("constrained")
    figure.legend(
        handles=handles, loc="outside lower center", ncol=len(handles), frameon=False, fontsize=9
    )
    return figure


def write(
    path: str | os.PathLike,
    rows: list[Mapping[str, Any]],
    claims: list[Mapping[str, Any]],
) -> Path:
    """Draw the level claims among `rows` (their short names from the claims table `claims`)
    and write the PNG to `path`, atomically."""
    names = {claim["id"]: claim["short"] for claim in claims if claim.get("short")}
    return save_figure(draw(rows, names), path)

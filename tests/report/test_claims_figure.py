"""The claims figure: one row per level claim, the paper's number and ours with its interval."""

from __future__ import annotations

from pathlib import Path

from matplotlib.colors import to_hex
from matplotlib.container import ErrorbarContainer

from rsn.report import claims_figure
from rsn.report.verdicts import INCONCLUSIVE, NOT_REPRODUCED, REPRODUCED


def _row(id_: str, kind: str, paper, ours, interval, verdict: str) -> dict:
    return {"id": id_, "kind": kind, "paper": paper, "ours": ours, "interval": interval,
            "verdict": verdict}  # fmt: skip


ROWS = [
    _row("seg", "level", 0.90, 0.87, [0.84, 0.89], NOT_REPRODUCED),
    _row("seg_vs_grabcut", "ordering", [0.90, 0.84], 0.10, [0.05, 0.15], REPRODUCED),
    _row("rg", "level", 0.92, 0.89, [0.84, 0.92], REPRODUCED),
    _row("contact", "mechanism", None, {"misalignment": 1.0}, None, REPRODUCED),
    _row("no_interval", "level", 0.62, 0.53, None, INCONCLUSIVE),
    _row("unmeasured", "level", 0.95, None, None, INCONCLUSIVE),
]


def _paper_markers(axes) -> list:
    return [line for line in axes.lines if line.get_marker() == "D"]


def test_one_row_per_level_claim_labelled_by_its_short_name() -> None:
    figure = claims_figure.draw(ROWS, {"seg": "proposed: max F1", "rg": "RG: success"})
    (axes,) = figure.axes
    labels = [label.get_text() for label in axes.get_yticklabels()]
    assert labels == ["proposed: max F1", "RG: success", "no_interval", "unmeasured"]
    assert [tick for tick in axes.get_yticks()] == [0, 1, 2, 3]
    assert axes.get_ylim() == (3.5, -0.5)  # the first claim on top
    # The paper's number of every level claim, on its row.
    assert [(line.get_xdata()[0], line.get_ydata()[0]) for line in _paper_markers(axes)] == [
        (0.90, 0), (0.92, 1), (0.62, 2), (0.95, 3)
    ]  # fmt: skip


def test_ours_has_a_bar_only_with_an_interval_and_the_colour_of_its_verdict() -> None:
    (axes,) = claims_figure.draw(ROWS).axes
    bars = [c for c in axes.containers if isinstance(c, ErrorbarContainer)]
    assert len(bars) == 2  # seg and rg; no_interval has no bar, unmeasured no point
    for container, (low, high), verdict, y in zip(
        bars, ([0.84, 0.89], [0.84, 0.92]), (NOT_REPRODUCED, REPRODUCED), (0, 1), strict=True
    ):
        point, _, (segments,) = container.lines
        assert (point.get_xdata()[0], point.get_ydata()[0]) == (
            ROWS[0 if y == 0 else 2]["ours"],
            y,
        )
        ((x0, _), (x1, _)) = segments.get_segments()[0]
        assert (x0, x1) == (low, high)
        assert to_hex(point.get_color()) == claims_figure.COLOURS[verdict]
    bare = [
        line
        for line in axes.lines
        if line.get_marker() == "o" and all(line is not c.lines[0] for c in bars)
    ]
    assert [(line.get_xdata()[0], line.get_ydata()[0]) for line in bare] == [(0.53, 2)]
    assert to_hex(bare[0].get_color()) == claims_figure.COLOURS[INCONCLUSIVE]


def test_no_level_claim_is_an_empty_figure_and_write_saves_a_png(tmp_path: Path) -> None:
    (axes,) = claims_figure.draw([ROWS[1], ROWS[3]]).axes
    assert axes.get_yticklabels() == [] and not axes.containers and not _paper_markers(axes)
    claims = [{"id": "seg", "short": "proposed: max F1"}, {"id": "rg"}]
    path = claims_figure.write(tmp_path / "figures" / "claims.png", ROWS, claims)
    assert path.read_bytes().startswith(b"\x89PNG\r\n\x1a\n")
    assert list(path.parent.iterdir()) == [path]  # written atomically: no temporary left

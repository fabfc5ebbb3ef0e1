"""The report's blocks rendered as Markdown and as one self-contained HTML page.

A report is a list of renderer-neutral blocks ``(kind, *content)``: ``("h1", text)``,
``("h2", text)``, ``("p", text)``, ``("list", items)``, ``("table", header, rows)``,
``("code", summary, text)`` and
``("figure", {"number", "title", "caption", "config", "path"})``.
"""

from __future__ import annotations

import base64
import html
import math
import os
from pathlib import Path

from rsn.report.verdicts import VERDICTS


def format_number(value: float | None, *, signed: bool = False) -> str:
    """Three significant decimals (integers as such); ``—`` for a missing value."""
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "—"
    if float(value).is_integer() and abs(value) >= 10:
        return f"{value:+.0f}" if signed else f"{value:.0f}"
    return f"{value:+.3f}" if signed else f"{value:.3f}"


def _figure_title(figure: dict) -> str:
    return f"Figure {figure['number']}: {figure['title']}"


def markdown_table(header: list[str], rows: list[list]) -> list[str]:
    """A Markdown table's lines."""
    return [
        "| " + " | ".join(header) + " |",
        "|" + "---|" * len(header),
        *("| " + " | ".join(str(cell) for cell in row) + " |" for row in rows),
    ]


def to_markdown(blocks: list[tuple], *, base: Path) -> str:
    """Render `blocks` as Markdown; figure paths relative to the folder `base`."""
    lines: list[str] = []
    for kind, *content in blocks:
        if kind in ("h1", "h2"):
            lines += ["#" * int(kind[1]) + " " + content[0], ""]
        elif kind == "p":
            lines += [content[0], ""]
        elif kind == "list":
            lines += [*(f"- {item}" for item in content[0]), ""]
        elif kind == "table":
            lines += [*markdown_table(*content), ""]
        elif kind == "code":
            summary, text = content
            lines += [f"{summary}:", "", "```yaml", text.rstrip(), "```", ""]
        elif kind == "figure":
            (figure,) = content
            relative = os.path.relpath(figure["path"], base)
            lines += [
                f"### {_figure_title(figure)}",
                "",
                f"![Figure {figure['number']}]({relative})",
                "",
                f"{figure['caption']} (config: `{figure['config']}`)",
                "",
            ]
    return "\n".join(lines)


def _cell(value: object) -> str:
    text = html.escape(str(value))
    if value in VERDICTS:
        return f"<td class='verdict {str(value).replace(' ', '-')}'>{text}</td>"
    return f"<td>{text}</td>"


def to_html(blocks: list[tuple]) -> str:
    """Render `blocks` as one self-contained HTML page (figures embedded as data URIs)."""
    escape = html.escape
    parts = ["<!doctype html><html lang='en'><head><meta charset='utf-8'>"]
    for kind, *content in blocks:
        if kind == "h1":
            parts.append(f"<title>{escape(content[0])}</title><style>{_CSS}</style></head><body>")
            parts.append(f"<h1>{escape(content[0])}</h1>")
        elif kind in ("h2", "p"):
            parts.append(f"<{kind}>{escape(content[0])}</{kind}>")
        elif kind == "list":
            parts.append("<ul>" + "".join(f"<li>{escape(i)}</li>" for i in content[0]) + "</ul>")
        elif kind == "table":
            header, rows = content
            cells = "".join(f"<th>{escape(cell)}</th>" for cell in header)
            body = "".join("<tr>" + "".join(_cell(cell) for cell in row) + "</tr>" for row in rows)
            parts.append(f"<table><tr>{cells}</tr>{body}</table>")
        elif kind == "code":
            summary, text = content
            parts.append(
                f"<details><summary>{escape(summary)}</summary><pre>{escape(text)}</pre></details>"
            )
        elif kind == "figure":
            (figure,) = content
            data = base64.b64encode(Path(figure["path"]).read_bytes()).decode("ascii")
            parts.append(
                f"<figure><img alt='Figure {figure['number']}' "
                f"src='data:image/png;base64,{data}'><figcaption><b>"
                f"{escape(_figure_title(figure))}.</b> {escape(figure['caption'])} "
                f"<i>(config: {escape(figure['config'])})</i></figcaption></figure>"
            )
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"


_CSS = """
body { font: 15px/1.45 system-ui, sans-serif; max-width: 1100px; margin: 2em auto; padding: 0 1em;
       color: #222; }
table { border-collapse: collapse; margin: .5em 0 1em; }
th, td { border: 1px solid #ccc; padding: .3em .7em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f2f2f2; }
td.verdict { font-weight: 600; text-align: left; }
td.reproduced { background: #e3f4e1; }
td.not-reproduced { background: #fbe3e1; }
td.inconclusive { background: #fdf3d7; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 14px; color: #444; margin-top: .4em; }
pre { background: #f7f7f7; padding: .6em; overflow-x: auto; font-size: 13px; }
"""


CLAIMS_HEADER = ["claim", "section", "paper", "ours [95% interval]", "test", "p", "verdict"]


def claims_table(claims: list[dict]) -> tuple[list[str], list[list[str]]]:
    """The claims table (header, rows) of ``claims.json``'s rows: the report's first table and
    the README's results table, rendered by this one function so that they cannot differ."""
    rows = []
    for claim in claims:
        ours = claim["ours"]
        if isinstance(ours, dict):
            shown = "; ".join(f"{label} {format_number(v)}" for label, v in ours.items())
        else:
            shown = format_number(ours)
            if claim["interval"]:
                lo, hi = claim["interval"]
                shown += f" [{format_number(lo)}, {format_number(hi)}]"
        verdict = claim["verdict"]
        if claim.get("samples_to_decide"):
            verdict += f" (≈{claim['samples_to_decide']} samples would decide)"
        rows.append(
            [
                claim["claim"],
                claim["section"],
                _paper(claim["paper"]),
                shown,
                claim["test"],
                format_number(claim["p"]),
                verdict,
            ]
        )
    return CLAIMS_HEADER, rows


DIAGNOSES_INTRO = "Why the claims that do not hold here do not (numbers from this run):"


def claims_diagnoses(claims: list[dict]) -> list[str]:
    """One line per claim that does not hold and carries a diagnosis (``claims.json``): the
    claim, its verdict, then the diagnosis, in the claims' order."""
    return [
        f"{claim['claim']} ({claim['verdict']}): {claim['diagnosis']}"
        for claim in claims
        if claim.get("diagnosis")
    ]


def _paper(value: object) -> str:
    if isinstance(value, list):
        return " / ".join(_paper(v) for v in value)
    return format_number(value) if isinstance(value, int | float) else str(value or "—")

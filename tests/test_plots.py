"""``dvc plots show`` renders offline: no CDN, and every plot's spec renders with Vega here."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import vl_convert

from rsn.pipeline.plots import TEMPLATE_NAME, VEGA_LITE, write_template

REPO = Path(__file__).resolve().parents[1]


def test_dvc_is_configured_with_the_offline_template() -> None:
    config = (REPO / ".dvc/config").read_text()
    assert f"html_template = {TEMPLATE_NAME}" in config


def test_dvc_plots_show_renders_offline(tmp_path: Path) -> None:
    template = write_template(tmp_path / "offline.html")
    text = template.read_text()
    assert "{plot_divs}" in text and "{scripts}" not in text
    assert "<script src" not in text and "vegaEmbed" in text
    assert len(text) > 100_000  # the libraries themselves, not a link to them

    subprocess.run(
        ["dvc", "plots", "show", "--html-template", str(template), "-o", str(tmp_path / "html")],
        cwd=REPO,
        capture_output=True,
        check=True,
    )
    page = (tmp_path / "html/index.html").read_text()
    assert "cdn.jsdelivr" not in page and "<script src" not in page
    assert page.count("vegaEmbed('#") >= 3

    # Every Vega plot's filled-in specification renders with the same Vega, here, offline.
    shown = subprocess.run(
        ["dvc", "plots", "show", "--json"], cwd=REPO, capture_output=True, text=True, check=True
    )
    rendered = 0
    for name, entries in json.loads(shown.stdout)["data"].items():
        for entry in entries:
            if entry.get("type") == "vega":
                svg = vl_convert.vegalite_to_svg(entry["content"], vl_version=VEGA_LITE)
                assert svg.startswith("<svg") and "<path" in svg, name
                rendered += 1
    assert rendered >= 3

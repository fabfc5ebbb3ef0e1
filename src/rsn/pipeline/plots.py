"""``dvc plots show`` offline: an HTML template with Vega, Vega-Lite and Vega-Embed inlined.

DVC's default page loads the three libraries from a CDN, so on a machine without network the
plots stay blank. DVC takes a custom template (``.dvc/config``: ``plots.html_template``); one
without a ``{scripts}`` placeholder gets no CDN tags. This module writes such a template with
the libraries inlined from the ``vl-convert-python`` package (PyPI), whose bundle defines
``vegaEmbed`` globally, as DVC's plot snippets expect. ``make install`` writes it.

Run as ``python -m rsn.pipeline.plots`` (writes :data:`TEMPLATE`).
"""

from __future__ import annotations

import os
from pathlib import Path

from rsn.io import write_text
from rsn.pipeline.config import CONF_DIR

# Relative to .dvc/, as DVC reads plots.html_template.
TEMPLATE_NAME = "plots/offline.html"
TEMPLATE = CONF_DIR.parent / ".dvc" / TEMPLATE_NAME
# DVC's plot templates are Vega-Lite 5 specifications.
VEGA_LITE = "5.21"

_PAGE = """<!DOCTYPE html>
<html>
<head>
    <meta charset="utf-8">
    {refresh_tag}
    <title>DVC Plot</title>
    <script>
BUNDLE
    </script>
    <style>
        table {
            border-spacing: 15px;
        }
    </style>
</head>
<body>
    {plot_divs}
</body>
</html>
"""


def write_template(path: str | os.PathLike = TEMPLATE) -> Path:
    """Write the offline template to `path`; return it."""
    import vl_convert

    bundle = vl_convert.javascript_bundle(vl_version=VEGA_LITE)
    # The bundle sits in an inline <script>: a literal end tag inside it would close it early.
    bundle = bundle.replace("</script", "<\\/script")
    write_text(path, _PAGE.replace("BUNDLE", bundle))
    return Path(path)


if __name__ == "__main__":
    print(write_template())

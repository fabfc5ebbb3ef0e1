"""Reading our numbers out of the pipeline's metrics files (JSON), for the claims and the report."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any


def read_metrics(path: str | Path) -> dict[str, Any]:
    """The parsed metrics file at `path`.

    Raises
    ------
    ValueError
        Naming the file, when it is missing or not JSON.
    """
    path = Path(path)
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ValueError(f"{path}: metrics file missing (run its stage first)") from None
    except json.JSONDecodeError as error:
        raise ValueError(f"{path}: not valid JSON ({error})") from None


def lookup(metrics: Mapping[str, Any], key: str) -> Any:
    """The value at dotted `key` in `metrics`, or None where the path is absent; a part that is
    an integer indexes a list (``dose_response.olg_error_at_paper_rate_ci.0``)."""
    node: Any = metrics
    for part in key.split("."):
        if isinstance(node, list) and part.isdigit() and int(part) < len(node):
            node = node[int(part)]
        elif isinstance(node, Mapping) and part in node:
            node = node[part]
        else:
            return None
    return node


def number(value: Any) -> float | None:
    """`value` as a float when it is a number (not a bool), else None."""
    return float(value) if isinstance(value, int | float) and not isinstance(value, bool) else None

"""The one reader of ``paths.grasp_sigma`` (written by stage ``grasp_calibrate_sigma``)."""

from __future__ import annotations

import json
from pathlib import Path


def read_sigma_ref(path: str | Path) -> float:
    """sigma_ref from ``grasp_calibrate_sigma``'s JSON at `path`.

    Raises
    ------
    ValueError
        Naming `path`: the file is missing (run ``grasp_calibrate_sigma``) or holds no numeric
        ``sigma_ref``.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{path}: missing; run stage grasp_calibrate_sigma first")
    try:
        return float(json.loads(path.read_text(encoding="utf-8"))["sigma_ref"])
    except (json.JSONDecodeError, KeyError, TypeError, ValueError) as error:
        raise ValueError(f"{path}: no numeric sigma_ref ({error})") from None

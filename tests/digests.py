"""sha256 of a workspace's outputs, for tests that prove a run left them, or wrote them, alike."""

from __future__ import annotations

import hashlib
from pathlib import Path


def output_digests(root: Path) -> dict[str, str]:
    """sha256 of every file below `root`'s ``data/`` and ``reports/``, by path below `root`."""
    return {
        str(path.relative_to(root)): hashlib.sha256(path.read_bytes()).hexdigest()
        for folder in ("data", "reports")
        for path in sorted((root / folder).rglob("*"))
        if path.is_file()
    }

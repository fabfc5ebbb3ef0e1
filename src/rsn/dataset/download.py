"""Stage ``download``: fetch, unpack safely and verify the dataset into ``paths.raw``."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

from omegaconf import DictConfig

from rsn.dataset.archive import fetch, resolve_sources, safe_extract
from rsn.dataset.manifest import verify
from rsn.io import atomic_path, scratch_dir, sha256_of, write_json

log = logging.getLogger(__name__)


def run(cfg: DictConfig) -> dict[str, Any]:
    """Fetch the first readable of ``dataset.sources`` and ``paths.dataset_mirror``; verify it.

    Nothing is written to ``paths.raw`` unless the whole dataset verified: the archive is
    fetched into a scratch folder and unpacked into a temporary sibling that is renamed into
    place at the end. ``dvc.yaml`` declares the output ``persist``, so a failed run (a bad
    mirror, a corrupt archive) leaves the previous ``data/raw`` as it was.

    Then ``paths.raw_verified`` is written: the manifest's sha256 and the file count. The
    stages that read the dataset depend on this token instead of the folder; it is the same
    bytes for every verified copy, so a re-download does not rerun them.
    """
    raw = Path(cfg.paths.raw)
    manifest = Path(cfg.paths.manifest)
    sources = resolve_sources(list(cfg.dataset.sources), cfg.paths.dataset_mirror)
    with scratch_dir(raw) as scratch:
        archive = scratch / "dataset.zip"
        source = fetch(sources, archive, timeout_s=float(cfg.dataset.timeout_s))
        with atomic_path(raw, directory=True) as staging:
            files = safe_extract(archive, staging, name=source)
            verify(staging, manifest, name=raw)
        archive_bytes = archive.stat().st_size
    write_json(cfg.paths.raw_verified, {"manifest_sha256": sha256_of(manifest), "files": files})
    log.info("dataset verified: %d files from %s", files, source)
    return {
        "metrics": {"files": files, "archive_bytes": archive_bytes},
        "source": source,
    }

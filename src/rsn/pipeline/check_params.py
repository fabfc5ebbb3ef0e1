"""DVC stage ``check_params``: the whole configuration against its schema
(:mod:`rsn.pipeline.schema`).

Every other stage depends on this stage's output, so ``dvc repro`` runs it first and stops at a
bad parameter before DVC has removed any other stage's outputs. It tracks the whole
``params.yaml`` (a misspelt key added anywhere reruns it) and ``conf/`` (the schema's
defaults). It also loads the report's tables, the files of ``conf/`` that are not in
``params.yaml`` (:data:`rsn.report.tables.TABLES`): each must exist, parse and resolve against the
configuration, else one line names the file.

A queued DVC experiment (``dvc exp run --queue -S key=value``) has its ``params.yaml``
recomposed from ``conf/`` with only its ``-S`` overrides, so a workspace on the smoke profile
would queue a full run. The stage refuses an experiment whose profile is not the one of the
workspace it was queued from (``$DVC_ROOT/params.yaml``), with the ``-S`` to add.

Output, ``paths.params_check``: ``{"valid": true}``. It is the same for every valid
configuration, so a new parameter reruns this stage but none of the stages that do not read it.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml
from omegaconf import DictConfig, OmegaConf

from rsn.io import write_json
from rsn.pipeline import schema
from rsn.report import tables


def run(cfg: DictConfig) -> dict[str, Any]:
    """Check `cfg` (the whole configuration) and write ``paths.params_check``.

    Raises
    ------
    ValueError
        One line naming the first bad key, its value and what is allowed, the report's table
        that is missing or broken, or the profile a queued experiment lost.
    """
    resolved = OmegaConf.to_container(cfg, resolve=True)
    schema.check(resolved)
    tables.load(resolved, *tables.TABLES)
    root = os.environ.get("DVC_ROOT")
    if root and Path(root).resolve() != Path.cwd().resolve():
        check_queued_profile(cfg.profile.name, Path(root) / "params.yaml")
    write_json(cfg.paths.params_check, {"valid": True})
    return {"metrics": {}}


def check_queued_profile(profile: str, workspace_params: Path) -> None:
    """Refuse a queued experiment whose `profile` differs from its workspace's.

    Raises
    ------
    ValueError
        When ``profile.name`` in `workspace_params` is another profile.
    """
    if not workspace_params.is_file():
        return
    workspace = (yaml.safe_load(workspace_params.read_text(encoding="utf-8")) or {}).get(
        "profile", {}
    )
    expected = workspace.get("name") if isinstance(workspace, dict) else None
    if expected and expected != profile:
        raise ValueError(
            f"params.yaml: profile.name={profile}, but the workspace is on {expected}: each "
            f"`dvc exp run -S` recomposes conf/, so queue with `-S profile={expected}` too"
        )

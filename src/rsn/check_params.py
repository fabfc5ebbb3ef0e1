"""DVC stage ``check_params``: the whole configuration against its schema (:mod:`rsn.schema`).

Every other stage depends on this stage's output, so ``dvc repro`` runs it first and stops at a
bad parameter before DVC has removed any other stage's outputs. It tracks the whole
``params.yaml`` (a misspelt key added anywhere reruns it) and ``conf/`` (the schema's
defaults).

Output, ``paths.params_check``: ``{"valid": true}``. It is the same for every valid
configuration, so a new parameter reruns this stage but none of the stages that do not read it.
"""

from __future__ import annotations

from typing import Any

from omegaconf import DictConfig, OmegaConf

from rsn import schema
from rsn.io import write_json


def run(cfg: DictConfig) -> dict[str, Any]:
    """Check `cfg` (the whole configuration) and write ``paths.params_check``.

    Raises
    ------
    ValueError
        One line naming the first bad key, its value and what is allowed.
    """
    schema.check(OmegaConf.to_container(cfg, resolve=True))
    write_json(cfg.paths.params_check, {"valid": True})
    return {"metrics": {}}

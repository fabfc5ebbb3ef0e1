"""The report's tables: data in ``conf/`` that is not in ``params.yaml``.

The claims (``conf/report/claims.yaml``), the report's experiment tables
(``conf/report/experiments.yaml``) and its figure list with the claims figure's caption
(``conf/report/figures.yaml``) are texts and tables, not parameters: they are not in the Hydra
defaults list, so ``params.yaml`` (which DVC parses once per stage) does not hold them. A stage
that reads one lists it as a dep in ``dvc.yaml`` (``${paths.report_claims}`` ...) and reads it
with :func:`load`, which resolves its ``${...}`` (``${paths.segmentation_reports}``,
``${report.paper.grasping.success_rate.olg}``) against the stage's configuration, as if the file
were merged under ``report``: an interpolation into a key that the stage does not list fails, as
reading that key would.

:data:`TABLES` says which ``paths`` key names each file and which top-level keys it holds;
stage ``check_params`` loads every one of them first, so a missing or broken file stops
``dvc repro`` before any output is removed.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, ListConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

# paths key -> {top-level key of the file: the type its value must have}
TABLES: dict[str, dict[str, type]] = {
    "report_claims": {"claims_rule": str, "claims": list},
    "report_experiments": {"experiments": list},
    "report_figures": {"figures": list, "claims_figure": dict},
}


def load(cfg: DictConfig | Mapping[str, Any], *keys: str) -> dict[str, Any]:
    """The tables of the files at ``paths.<key>`` for each of `keys`, resolved against `cfg`.

    Parameters
    ----------
    cfg : DictConfig or mapping
        A stage's configuration (its view), with ``paths`` and the keys the files interpolate.
    *keys : str
        Keys of :data:`TABLES`.

    Returns
    -------
    dict
        Every top-level key of the files (``claims``, ``claims_rule``, ``experiments``,
        ``figures``) to its resolved value, as plain containers.

    Raises
    ------
    ValueError
        One line naming the file: missing, not YAML, not the keys of :data:`TABLES`, or an
        interpolation that does not resolve.
    """
    container = cfg if isinstance(cfg, Mapping) and not isinstance(cfg, DictConfig) else None
    if container is None:
        container = OmegaConf.to_container(cfg, resolve=True)
    root = OmegaConf.create(dict(container))
    if "report" not in root:
        root.report = {}
    read: dict[str, tuple[Path, Any]] = {}
    for key in keys:
        path = Path(str(root.paths[key]))
        node = _read(path)
        expected = TABLES[key]
        if set(node) != set(expected):
            raise ValueError(
                f"{path}: holds {sorted(map(str, node))}; paths.{key} must hold {sorted(expected)}"
            )
        for name in expected:
            if name in root.report:
                raise ValueError(f"{path}: {name} is also a param (report.{name})")
            root.report[name] = node[name]
            read[name] = (path, expected[name])
    tables: dict[str, Any] = {}
    for name, (path, kind) in read.items():
        try:
            value = root.report[name]
            if isinstance(value, DictConfig | ListConfig):
                value = OmegaConf.to_container(value, resolve=True)
        except OmegaConfBaseException as error:
            raise ValueError(f"{path}: {' '.join(str(error).split())}") from None
        if not isinstance(value, kind):
            raise ValueError(f"{path}: {name} must be a {kind.__name__}")
        tables[name] = value
    return tables


def _read(path: Path) -> DictConfig:
    if not path.is_file():
        raise ValueError(f"{path}: no such file (one of the report's tables in conf/)")
    try:
        node = OmegaConf.load(path)
    except Exception as error:  # noqa: BLE001 - any YAML error is the file's
        first = str(error).strip().splitlines()[0] if str(error).strip() else type(error).__name__
        raise ValueError(f"{path}: does not parse as YAML ({first})") from None
    if not isinstance(node, DictConfig):
        raise ValueError(f"{path}: must be a YAML mapping")
    return node

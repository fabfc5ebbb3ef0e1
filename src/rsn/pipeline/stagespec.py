"""A stage's contract, read from ``dvc.yaml``: the params it lists, and where it reads and writes.

``dvc.yaml`` is the single source of truth of what a stage may touch. The wrapper
(:mod:`rsn.pipeline.cli`) uses it twice:

* **where the stage writes.** Every ``paths.*`` key that appears in one of the stage's ``outs``
  is an output location; every other path is an input (or unrelated) and stays in the
  workspace. Under Hydra the output keys are rebased under the job folder
  (:func:`place_paths`), so a Hydra run, single or ``-m``, never writes the DVC workspace.
* **what the stage reads.** The stage receives a read-only view of the configuration holding
  only the keys its ``params:`` list names, plus ``paths``, ``tracking``, ``jobs`` and
  ``executor`` (:func:`stage_view`); reading any other key raises.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import yaml
from omegaconf import DictConfig, OmegaConf

from rsn.pipeline.config import CONF_DIR

DVC_YAML = CONF_DIR.parent / "dvc.yaml"
# Keys every stage receives whatever it lists: where files are, the MLflow store, the worker
# count and where the workers run. None of them is a hashed param: they decide where and how
# fast, never what is written.
ALWAYS = ("paths", "tracking", "jobs", "executor")
_PATH_KEY = re.compile(r"\$\{\s*paths\.([A-Za-z0-9_]+)\s*\}")


@dataclass(frozen=True)
class StageSpec:
    """One stage of ``dvc.yaml``: its ``params`` keys and its ``deps``/``outs`` templates.

    ``all_params`` is true for a stage that lists ``params.yaml`` itself (``- params.yaml:``,
    no keys): DVC then hashes the whole file, and the stage sees every key.
    """

    name: str
    params: tuple[str, ...]
    deps: tuple[str, ...]
    outs: tuple[str, ...]
    all_params: bool = False

    @classmethod
    def load(cls, stage: str, dvc_yaml: Path = DVC_YAML) -> StageSpec:
        """The stage named `stage` of `dvc_yaml`.

        Raises
        ------
        ValueError
            When `dvc_yaml` has no such stage.
        """
        stages = yaml.safe_load(Path(dvc_yaml).read_text(encoding="utf-8")).get("stages", {})
        if stage not in stages:
            raise ValueError(f"{dvc_yaml}: no stage {stage!r}; it has {sorted(stages)}")
        block = stages[stage]
        entries = block.get("params", [])
        return cls(
            name=stage,
            params=tuple(_param_keys(entries)),
            deps=tuple(_entry_path(entry) for entry in block.get("deps", [])),
            outs=tuple(_entry_path(entry) for entry in block.get("outs", [])),
            all_params=any(
                isinstance(entry, Mapping) and "params.yaml" in entry and not entry["params.yaml"]
                for entry in entries
            ),
        )

    @property
    def out_keys(self) -> frozenset[str]:
        """The ``paths.*`` keys named in the stage's ``outs``: where it writes."""
        return frozenset(key for out in self.outs for key in _PATH_KEY.findall(out))

    def expand(self, templates: tuple[str, ...], paths: Mapping[str, Any]) -> list[str]:
        """`templates` (``deps`` or ``outs``) with ``${paths.X}`` replaced from `paths`."""
        return [_PATH_KEY.sub(lambda match: str(paths[match.group(1)]), t) for t in templates]


def _param_keys(entries: list[Any]) -> list[str]:
    keys: list[str] = []
    for entry in entries:
        if isinstance(entry, str):
            keys.append(entry)
        elif isinstance(entry, Mapping):
            # ``- params.yaml: [a, b]``: only params.yaml is the composed configuration.
            keys.extend(entry.get("params.yaml", None) or [])
    return keys


def _entry_path(entry: str | Mapping[str, Any]) -> str:
    return entry if isinstance(entry, str) else next(iter(entry))


def place_paths(
    paths: Mapping[str, Any],
    spec: StageSpec,
    *,
    workspace: Path,
    job_dir: Path | None,
) -> dict[str, str | None]:
    """Every ``paths`` key as the path the stage must use.

    Parameters
    ----------
    paths : mapping of str to path-like
        The resolved ``paths`` section (no interpolations left): a relative path is relative to
        the workspace.
    spec : StageSpec
    workspace : Path
        The repository root the relative paths refer to.
    job_dir : Path or None, keyword-only
        The Hydra job folder. ``None`` (``--params`` mode, what DVC runs) returns `paths`
        unchanged: DVC's own workspace is the one to write.

    Returns
    -------
    dict of str to str
        Keys of ``spec.out_keys`` under `job_dir` (``data/raw`` -> ``JOB/data/raw``), the
        others absolute in `workspace`, so that the stage reads its inputs where DVC keeps them
        and writes nothing there. Because the section is resolved first, an input defined from
        an output folder (``grasp_sigma: ${.grasp_reports}/sigma.json``) stays in the workspace.

    Raises
    ------
    ValueError
        For an output key given as an absolute path inside `workspace`: that would write the
        DVC workspace from a Hydra run (use ``--params`` mode, or ``dvc exp run``).
    """
    if job_dir is None:
        return {key: None if value is None else str(value) for key, value in paths.items()}
    workspace = workspace.resolve()
    placed: dict[str, str | None] = {}
    for key, value in paths.items():
        if value is None:  # a path that is off (``paths.dataset_mirror=null``)
            placed[key] = None
            continue
        path = Path(str(value))
        if key not in spec.out_keys:
            placed[key] = str(path if path.is_absolute() else workspace / path)
        elif not path.is_absolute():
            placed[key] = str(job_dir / path)
        elif path.resolve().is_relative_to(workspace):
            raise ValueError(
                f"paths.{key}={path} is an output of stage {spec.name} inside the DVC workspace "
                f"{workspace}; a Hydra run writes only under its job folder (give a relative "
                "path, or run the stage with --params through DVC)"
            )
        else:
            placed[key] = str(path)
    return placed


def staged_inputs(
    paths: Mapping[str, Any], spec: StageSpec, *, workspace: Path, job_dir: Path | None
) -> list[tuple[Path, Path]]:
    """``(workspace file, job-folder copy)`` of each dep that lies in one of the stage's outputs.

    ``segment_report`` reads ``${paths.segmentation_reports}/proposed.json`` and writes beside it:
    once ``segmentation_reports`` is rebased, the stage would look for its input in the job
    folder. The wrapper copies such inputs there first, so the stage reads the workspace's bytes
    where it expects them. Empty in ``--params`` mode.
    """
    if job_dir is None:
        return []
    placed = place_paths(paths, spec, workspace=workspace, job_dir=job_dir)
    anchored = place_paths(paths, spec, workspace=workspace, job_dir=workspace)
    inside = tuple(dep for dep in spec.deps if set(_PATH_KEY.findall(dep)) & spec.out_keys)
    return [
        (Path(source), Path(copy))
        for source, copy in zip(
            spec.expand(inside, anchored), spec.expand(inside, placed), strict=True
        )
    ]


def stage_view(
    config: Mapping[str, Any], spec: StageSpec, paths: Mapping[str, str | None]
) -> DictConfig:
    """The read-only configuration stage `spec` may read: its listed params and :data:`ALWAYS`.

    Parameters
    ----------
    config : mapping
        The whole resolved configuration (``params.yaml``, or Hydra's composition).
    spec : StageSpec
    paths : mapping
        The stage's ``paths`` (from :func:`place_paths`).

    Returns
    -------
    omegaconf.DictConfig
        Read-only and in struct mode: reading a key that ``dvc.yaml`` does not list for the
        stage raises ``ConfigAttributeError``/``ConfigKeyError`` (a ``KeyError`` once turned
        into a container), so a stage cannot depend on a param DVC does not hash.

    Raises
    ------
    ValueError
        When a listed key is not in `config`.
    """
    kept = config if spec.all_params else ALWAYS
    view: dict[str, Any] = {key: config[key] for key in kept if key in config}
    view["paths"] = dict(paths)
    for key in spec.params:
        _put(view, key, _select(config, key, spec.name))
    frozen = OmegaConf.create(view)
    OmegaConf.set_struct(frozen, True)
    OmegaConf.set_readonly(frozen, True)
    return frozen


def stage_params(view: DictConfig) -> dict[str, Any]:
    """The part of `view` that is the stage's hashed params (what MLflow logs as params)."""
    return {
        key: value
        for key, value in OmegaConf.to_container(view, resolve=True).items()
        if key not in ALWAYS
    }


def _select(config: Mapping[str, Any], key: str, stage: str) -> Any:
    node: Any = config
    for part in key.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise ValueError(f"dvc.yaml: stage {stage} lists param {key!r}, not in the config")
        node = node[part]
    return node


def _put(tree: dict[str, Any], key: str, value: Any) -> None:
    *parents, leaf = key.split(".")
    for part in parents:
        tree = tree.setdefault(part, {})
    if isinstance(value, Mapping) and isinstance(tree.get(leaf), Mapping):
        for name, child in value.items():
            _put(tree[leaf], name, child)
    else:
        tree[leaf] = value

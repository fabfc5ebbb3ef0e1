"""Entry point shared by the stage scripts in ``stages/``.

A stage is a ``run(cfg) -> dict`` in the library that reads its inputs and writes its outputs;
this module is its wrapper. It runs the stage two ways:

``python stages/NAME.py --params params.yaml [key=value ...]``
    What ``dvc.yaml`` calls, and the only mode that writes the DVC workspace. The committed
    ``params.yaml`` *is* the configuration (``dvc repro`` never composes Hydra; ``dvc exp run
    -S`` composes ``conf/`` into ``params.yaml`` first). Overrides are parsed and applied as
    Hydra applies them, so a key that is not in the configuration is an error.
``python stages/NAME.py [hydra overrides] [-m]``
    Plain Hydra: ``conf/`` is composed with the overrides; ``-m`` sweeps them (joblib launcher,
    both cores; any launcher plugin). The stage reads its inputs from the workspace and writes
    every output, data and reports, under its job folder
    (:func:`rsn.pipeline.stagespec.place_paths`), so no sweep ever touches what DVC tracks.

Either way the whole configuration is checked against its schema first (:mod:`rsn.pipeline.schema`),
before any file is touched, and the stage sees only its own config
(:func:`rsn.pipeline.stagespec.stage_view`: the keys its ``dvc.yaml`` ``params:`` list names, plus
``paths``, ``tracking``, ``jobs`` and ``executor``), runs as one MLflow run
(:mod:`rsn.pipeline.tracking`) holding those params, its metrics and its artifacts, with its
parallel loops where ``executor`` says (:mod:`rsn.pipeline.executor`), and takes its worker
processes down with it (:mod:`rsn.pipeline.guardian`). Bad input (a ``ValueError``) is one line on
stderr, never a traceback.
"""

from __future__ import annotations

import logging
import os
import shutil
import signal
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from rsn.io import remove_stale_temporaries_below
from rsn.pipeline import guardian, schema, tracking
from rsn.pipeline.config import CONF_DIR
from rsn.pipeline.executor import executor
from rsn.pipeline.stagespec import StageSpec, place_paths, stage_params, stage_view, staged_inputs

StageFn = Callable[[DictConfig], dict[str, Any]]
log = logging.getLogger("rsn")
WORKSPACE = CONF_DIR.parent
LOG_FORMAT = "%(asctime)s %(name)s %(levelname)s %(message)s"


def execute(
    spec: StageSpec,
    run: StageFn,
    config: DictConfig,
    *,
    workspace: Path,
    job_dir: Path | None = None,
    tags: dict[str, str] | None = None,
    source: str = "params.yaml",
) -> dict[str, Any]:
    """Run `run` on the view of `config` for stage `spec`, as one MLflow run; return its result.

    Parameters
    ----------
    spec : StageSpec
    run : callable
        Returns ``{"metrics": {...}, "artifacts": [paths]}`` (both optional); the metrics, the
        wall time and the artifacts are logged.
    config : DictConfig
        The whole configuration (``params.yaml`` or Hydra's composition).
    workspace : Path, keyword-only
        The DVC workspace the relative paths refer to.
    job_dir : Path or None, keyword-only
        The Hydra job folder that receives every output; ``None`` writes the workspace.
    tags : dict, keyword-only
        Extra MLflow tags (the Hydra trial).
    source : str, keyword-only
        What `config` came from, for the error lines.

    Raises
    ------
    ValueError
        When `config` breaks the schema (:func:`rsn.pipeline.schema.check`), before anything is
        written.
    """
    resolved = OmegaConf.to_container(config, resolve=True)
    schema.check(resolved, source)
    paths = place_paths(resolved["paths"], spec, workspace=workspace, job_dir=job_dir)
    for original, copy in staged_inputs(
        resolved["paths"], spec, workspace=workspace, job_dir=job_dir
    ):
        _copy_input(original, copy)
    root = tracking.store_root(workspace)
    resolved["tracking"] = {
        **resolved["tracking"],
        "uri": tracking.store_uri(resolved["tracking"], root),
    }
    view = stage_view(resolved, spec, paths)
    run_tags = {
        "rsn.jobs": str(view.get("jobs", "")),
        "rsn.executor": "{backend}@{address}".format(**resolved["executor"]),
        **(tags or {}),
    }
    if job_dir is not None:
        run_tags["rsn.output_dir"] = str(job_dir)
    fallback = tracking.local_uri(resolved["tracking"], root)
    with tracking.stage_run(
        spec.name, stage_params(view), view.tracking, run_tags, fallback=fallback
    ) as tracker:
        start = time.perf_counter()
        with executor(view):
            result = run(view)
        wall = time.perf_counter() - start
        log.info("stage %s finished in %.1f s", spec.name, wall)
        tracker.log_metrics({**result.get("metrics", {}), "wall_time_s": wall})
        for artifact in result.get("artifacts", []):
            tracker.log_artifact(artifact)
    return result


def _copy_input(source: Path, copy: Path) -> None:
    if not source.exists():
        return  # the stage reports its missing input itself
    copy.parent.mkdir(parents=True, exist_ok=True)
    if source.is_dir():
        shutil.copytree(source, copy, dirs_exist_ok=True)
    else:
        shutil.copy2(source, copy)


def params_config(argv: list[str]) -> DictConfig:
    """``params.yaml`` (``argv[0]``) with the Hydra-style overrides ``argv[1:]`` applied.

    Overrides go through Hydra's own parser and are applied in struct mode, as Hydra applies
    them to a composed config: ``key=value`` must name an existing key (``+key=value`` adds one,
    ``~key`` deletes), values are parsed by Hydra's grammar.

    Raises
    ------
    ValueError
        For a missing file, a malformed or misspelt override, a sweep, or a config group choice
        (``profile=smoke``: ``params.yaml`` is already composed).
    """
    from hydra._internal.config_loader_impl import ConfigLoaderImpl
    from hydra.core.override_parser.overrides_parser import OverridesParser
    from hydra.errors import HydraException
    from omegaconf.errors import OmegaConfBaseException

    if not argv:
        raise ValueError("usage: --params PARAMS.yaml [key=value ...]")
    path = Path(argv[0])
    if not path.is_file():
        raise ValueError(f"{path}: no such parameters file (run `make params` to compose it)")
    config = OmegaConf.load(path)
    OmegaConf.set_struct(config, True)
    groups = {folder.name for folder in CONF_DIR.iterdir() if folder.is_dir()}
    try:
        overrides = OverridesParser.create().parse_overrides(argv[1:])
        for override in overrides:
            if override.is_sweep_override():
                raise ValueError(f"{override.input_line}: a sweep needs Hydra mode (-m)")
            if override.key_or_group in groups and isinstance(override.value(), str):
                raise ValueError(
                    f"{override.input_line} chooses a config group, but {path} is already "
                    f"composed: use `dvc exp run -S {override.input_line}` or Hydra mode"
                )
        ConfigLoaderImpl._apply_overrides_to_config(overrides, config)
    except (HydraException, OmegaConfBaseException) as error:
        raise ValueError(" ".join(str(error).split())) from None
    return config


class StageError(Exception):
    """A stage's bad input under Hydra: printed as its one line (Hydra prints compact errors)."""


def _compact_hydra_error() -> type[Exception]:
    from hydra.errors import CompactHydraException

    return type("StageInputError", (StageError, CompactHydraException), {})


def _terminate(signum: int, frame: Any) -> None:
    # SIGTERM (``kill``, ``dvc queue kill``) unwinds like Ctrl-C: temporaries are removed and
    # the MLflow run is closed as KILLED.
    raise KeyboardInterrupt(f"signal {signum}")


def stage_main(stage: str, run: StageFn) -> None:
    """Command-line entry of stage `stage` (see the module docstring for the two modes)."""
    logging.basicConfig(level=logging.INFO, format=LOG_FORMAT)
    signal.signal(signal.SIGTERM, _terminate)
    guardian.watch_descendants()
    spec = StageSpec.load(stage)
    argv = sys.argv[1:]
    if argv[:1] == ["--params"]:
        try:
            config = params_config(argv[1:])
            execute(spec, run, config, workspace=Path.cwd(), tags=_dvc_tags(), source=argv[1])
        except ValueError as error:
            raise SystemExit(f"{stage}: error: {error}") from None
        return
    _hydra_main(spec, run)


def _dvc_tags() -> dict[str, str]:
    names = {"DVC_EXP_NAME": "dvc.exp_name", "DVC_EXP_BASELINE_REV": "dvc.exp_baseline"}
    return {tag: os.environ[name] for name, tag in names.items() if os.environ.get(name)}


def _hydra_main(spec: StageSpec, run: StageFn) -> None:
    import hydra
    from hydra.core.hydra_config import HydraConfig

    error_type = _compact_hydra_error()
    if not any(arg.startswith("hydra.job.name=") for arg in sys.argv[1:]):
        # Logs and job folders are named after the stage, not after this module.
        sys.argv.append(f"hydra.job.name={spec.name}")
    # Hydra's default job folders (outputs/, multirun/), under the repository wherever the
    # stage is started from: from stages/ they would land in the source tree.
    for key, folder in (("hydra.run.dir", "outputs"), ("hydra.sweep.dir", "multirun")):
        if not any(arg.startswith(f"{key}=") for arg in sys.argv[1:]):
            sys.argv.append(f"{key}={WORKSPACE / folder}/${{now:%Y-%m-%d}}/${{now:%H-%M-%S}}")

    @hydra.main(config_path=str(CONF_DIR), config_name="config", version_base="1.3")
    def _entry(config: DictConfig) -> None:
        hydra_cfg = HydraConfig.get()
        trial = hydra_cfg.job.override_dirname or "no overrides"
        label = f"trial {hydra_cfg.job.num} [{trial}]" if _is_multirun(hydra_cfg) else None
        _name_trial_in_logs(label)
        tags = {"rsn.trial": trial, "rsn.overrides": " ".join(hydra_cfg.overrides.task)}
        if label is not None:
            tags |= {
                "rsn.sweep_dir": str(hydra_cfg.sweep.dir),
                "hydra.job.num": str(hydra_cfg.job.num),
            }
        job_dir = Path(hydra_cfg.runtime.output_dir)
        for folder in ("outputs", "multirun"):
            # What killed (SIGKILL) Hydra jobs left half-written in their job folders.
            remove_stale_temporaries_below(WORKSPACE / folder)
        try:
            execute(
                spec,
                run,
                config,
                workspace=WORKSPACE,
                job_dir=job_dir,
                tags=tags,
                source="conf/ with overrides " + repr(" ".join(hydra_cfg.overrides.task)),
            )
        except ValueError as error:
            if label is None:  # a single run: the one line, as in --params mode
                raise SystemExit(f"{spec.name}: error: {error}") from None
            # A sweep's job: Hydra prints the trial's overrides, then this line.
            raise error_type(f"{spec.name}: error: {error}") from None

    _entry()


def _is_multirun(hydra_cfg: Any) -> bool:
    from hydra.types import RunMode

    return hydra_cfg.mode == RunMode.MULTIRUN


def _name_trial_in_logs(label: str | None) -> None:
    """Prefix every log line of this job with its trial (jobs of a sweep interleave)."""
    if label is None:
        return
    formatter = logging.Formatter(LOG_FORMAT.replace("%(message)s", f"{label} %(message)s"))
    for handler in logging.getLogger().handlers:
        handler.setFormatter(formatter)

"""The committed params.yaml is the composition of conf/, and every profile composes."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from omegaconf import OmegaConf
from omegaconf.errors import ConfigAttributeError

from rsn.pipeline.cli import execute
from rsn.pipeline.config import CONF_DIR, PARAMS, compose_params
from rsn.pipeline.stagespec import StageSpec

PROFILES = sorted(path.stem for path in (CONF_DIR / "profile").glob("*.yaml"))


def test_committed_params_equal_the_composition_of_conf(tmp_path: Path) -> None:
    composed = compose_params(tmp_path / "params.yaml")
    assert composed.read_text() == PARAMS.read_text(), (
        "params.yaml differs from conf/: run `make params` and commit both"
    )


@pytest.mark.parametrize("profile", PROFILES)
def test_every_profile_composes_and_resolves(profile: str, compose_config) -> None:
    cfg = compose_config(f"profile={profile}")
    resolved = OmegaConf.to_container(cfg, resolve=True)
    assert resolved["profile"]["name"] == profile
    assert "${" not in yaml.safe_dump(resolved)


def test_smoke_profile_shrinks_the_data(compose_config) -> None:
    full = compose_config("profile=full")
    smoke = compose_config("profile=smoke")
    assert full.augment.segmentation.originals is None
    assert 0 < len(smoke.augment.segmentation.originals) < 60


def test_conf_has_no_runtime_interpolations() -> None:
    for path in CONF_DIR.rglob("*.yaml"):
        text = path.read_text()
        assert "${hydra:" not in text and "${oc.env:" not in text, path


def test_dvc_yaml_paths_come_from_params() -> None:
    dvc_yaml = yaml.safe_load((CONF_DIR.parent / "dvc.yaml").read_text())
    params = yaml.safe_load(PARAMS.read_text())
    for name, stage in dvc_yaml["stages"].items():
        assert stage["cmd"].endswith("--params params.yaml"), name
        for out in stage.get("outs", []):
            path = next(iter(out)) if isinstance(out, dict) else out
            assert path.startswith("${paths."), f"stage {name}: out {path} not templated"
        for key in stage.get("params", []):
            if isinstance(key, dict):  # ``- params.yaml:``: the whole file
                continue
            node = params
            for part in key.split("."):
                assert part in node, f"stage {name}: param {key} not in params.yaml"
                node = node[part]


def test_a_stage_that_reads_an_unlisted_key_fails(tmp_path: Path, compose_config) -> None:
    """The view each stage runs on (rsn.pipeline.stagespec.stage_view), through the wrapper
    itself."""
    dvc_yaml = tmp_path / "dvc.yaml"
    dvc_yaml.write_text(
        yaml.safe_dump(
            {"stages": {"toy": {"cmd": "x", "params": ["seed", "grasp.rig"], "outs": []}}}
        )
    )
    spec = StageSpec.load("toy", dvc_yaml)
    config = compose_config("tracking.enabled=false")

    def reads_listed(cfg):
        return {"metrics": {"seed": cfg.seed, "force": cfg.grasp.rig.disc_mass, "n": cfg.jobs}}

    def reads_unlisted(cfg):
        return {"metrics": {"trials": cfg.grasp.trials_per_instrument}}

    result = execute(spec, reads_listed, config, workspace=tmp_path)
    assert result["metrics"]["seed"] == config.seed and result["metrics"]["n"] == config.jobs
    with pytest.raises(ConfigAttributeError, match="trials_per_instrument"):
        execute(spec, reads_unlisted, config, workspace=tmp_path)


def test_no_stage_hashes_the_worker_count_or_the_executor() -> None:
    """``jobs`` and ``executor`` decide how fast and where, never what: a stage listing them
    would rerun on ``jobs=1`` or on a cluster.

    ``check_params`` hashes the whole file, ``jobs`` too: it reruns, but its token is the same
    for every valid configuration, so nothing downstream does.
    """
    for name, stage in yaml.safe_load((CONF_DIR.parent / "dvc.yaml").read_text())["stages"].items():
        for key in stage.get("params", []):
            if isinstance(key, dict):
                assert name == "check_params", f"stage {name} hashes the whole params.yaml"
                continue
            for unhashed in ("jobs", "executor"):
                assert key.split(".")[0] != unhashed, f"stage {name} lists {key}"


# Wrappers that run a stage but cannot change what it writes: not DVC deps, so that editing
# them does not invalidate every cached output.
_WRAPPERS = {
    "rsn/pipeline/cli.py",
    "rsn/pipeline/config.py",
    "rsn/pipeline/tracking.py",
    "rsn/io.py",
    "rsn/__init__.py",
    "rsn/pipeline/stagespec.py",
    "rsn/pipeline/guardian.py",
    # Where the parallel loops run; tests/test_executor.py holds their outputs byte-identical.
    "rsn/pipeline/executor.py",
    # Checks the configuration before a stage runs, and cannot change what it writes; it is a
    # dep of check_params, the stage that reruns when the schema changes.
    "rsn/pipeline/schema.py",
}


def _rsn_imports(path: Path, src: Path) -> set[str]:
    """The rsn modules `path` imports, transitively, as ``rsn/....py`` paths below `src`."""
    import ast

    seen: set[str] = set()
    stack = [path]
    while stack:
        tree = ast.parse(stack.pop().read_text())
        for node in ast.walk(tree):
            names = []
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names = [node.module] + [f"{node.module}.{alias.name}" for alias in node.names]
            elif isinstance(node, ast.Import):
                names = [alias.name for alias in node.names]
            for name in names:
                if not name.startswith("rsn"):
                    continue
                for candidate in (
                    f"{name.replace('.', '/')}.py",
                    f"{name.replace('.', '/')}/__init__.py",
                ):
                    if (src / candidate).is_file() and candidate not in seen:
                        seen.add(candidate)
                        stack.append(src / candidate)
    return seen


def _has_code(path: Path) -> bool:
    """False for a module that is only a docstring (a package's ``__init__.py``)."""
    import ast

    body = ast.parse(path.read_text()).body
    return any(
        not (isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)) for node in body
    )


def test_every_stage_lists_the_library_modules_it_imports_as_deps() -> None:
    repo = CONF_DIR.parent
    dvc_yaml = yaml.safe_load((repo / "dvc.yaml").read_text())
    for name, stage in dvc_yaml["stages"].items():
        script = repo / stage["cmd"].split()[1]
        deps = {dep for dep in stage.get("deps", [])}
        needed = {f"src/{module}" for module in _rsn_imports(script, repo / "src")}
        needed -= {f"src/{module}" for module in _WRAPPERS}
        needed = {module for module in needed if _has_code(repo / module)}
        missing = sorted(needed - deps)
        assert not missing, f"stage {name}: imports {missing} but does not list them as deps"

"""The configuration's schema (rsn.pipeline.schema): every bad parameter is one line
naming the key, its value and what is allowed, and a random mutation of params.yaml never passes."""

from __future__ import annotations

import copy
import random
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml
from omegaconf import OmegaConf

from rsn.pipeline import schema
from rsn.pipeline.check_params import check_queued_profile
from rsn.pipeline.config import CONF_DIR, PARAMS

REPO = CONF_DIR.parent
PROFILES = sorted(path.stem for path in (CONF_DIR / "profile").glob("*.yaml"))


def _params() -> dict[str, Any]:
    return yaml.safe_load(PARAMS.read_text())


def _set(tree: dict[str, Any], key: str, value: Any) -> dict[str, Any]:
    tree = copy.deepcopy(tree)
    *parents, leaf = key.split(".")
    node = tree
    for part in parents:
        node = node[part]
    node[leaf] = value
    return tree


def test_the_committed_params_are_valid() -> None:
    assert schema.problems(_params()) == []


@pytest.mark.parametrize("profile", PROFILES)
def test_every_profile_is_valid(profile: str, compose_config) -> None:
    config = OmegaConf.to_container(compose_config(f"profile={profile}"), resolve=True)
    assert schema.problems(config) == []


# The bad parameters users met, each with the one line it now gives.
CASES = {
    "misspelt key beside the real one": (
        lambda p: _set(p, "segmentation.fodls", 5),
        "segmentation.fodls=5: unknown key; did you mean segmentation.folds?",
    ),
    "renamed key": (
        lambda p: _set(
            {k: v for k, v in p.items()},
            "segmentation",
            {("fodls" if k == "folds" else k): v for k, v in p["segmentation"].items()},
        ),
        "segmentation.folds: missing (renamed or deleted?); it must be an integer >= 2",
    ),
    "one fold": (
        lambda p: _set(p, "segmentation.folds", 1),
        "segmentation.folds=1: must be an integer >= 2",
    ),
    "confidence as a word": (
        lambda p: _set(p, "grasp.analysis.confidence", "high"),
        "grasp.analysis.confidence=high: must be a number in (0, 1)",
    ),
    "folds as a word": (
        lambda p: _set(p, "segmentation.folds", "abc"),
        "segmentation.folds=abc: must be an integer >= 2",
    ),
    "negative jobs": (lambda p: _set(p, "jobs", -2), "jobs=-2: must be an integer >= 1"),
    "no jobs": (lambda p: _set(p, "jobs", 0), "jobs=0: must be an integer >= 1"),
    "unknown grasp source": (
        lambda p: _set(p, "grasp.source", "robot"),
        "grasp.source=robot: must be one of 'sim', 'logs'",
    ),
    "unknown executor": (
        lambda p: _set(p, "executor.backend", "spark"),
        "executor.backend=spark: must be one of 'loky', 'dask'",
    ),
    "scheduler without a scheme": (
        lambda p: _set(p, "executor.address", "head:8786"),
        "executor.address=head:8786: must be 'local' or a scheduler address such as"
        " tcp://host:8786",
    ),
    "unknown protocol in a list": (
        lambda p: _set(p, "grasp.protocols", ["olg", "xx"]),
        'grasp.protocols=["olg", "xx"]: must be a list of strings, each one of '
        "'olg', 'rg', 'arg'",
    ),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_each_bad_parameter_of_the_issue_is_one_line(case: str) -> None:
    mutate, line = CASES[case]
    found = schema.problems(mutate(_params()))
    assert found[0] == line
    with pytest.raises(ValueError, match="^params.yaml: ") as error:
        schema.check(mutate(_params()))
    assert "\n" not in str(error.value)


def test_hydra_overrides_are_checked_too(compose_config) -> None:
    config = compose_config("profile=smoke", "segmentation.folds=1", "jobs=0")
    found = schema.problems(OmegaConf.to_container(config, resolve=True))
    assert found == [
        "segmentation.folds=1: must be an integer >= 2",
        "jobs=0: must be an integer >= 1",
    ]


def test_a_new_key_with_a_default_is_checked_with_its_defaults_type() -> None:
    """What a branch adding ``grasp.camera.lens`` and friends gets without a rule."""
    defaults = copy.deepcopy(schema.defaults())
    defaults["grasp"]["camera"]["lens"] = "kinect_v1"
    defaults["grasp"]["camera"]["fov_deg"] = [57.0, 43.0]
    defaults["grasp"]["studies"]["dose"] = {"levels": 5, "enabled": True}
    params = copy.deepcopy(defaults)
    assert schema.problems(params, defaults) == []
    assert schema.problems(_set(params, "grasp.studies.dose.levels", 2.5), defaults) == [
        "grasp.studies.dose.levels=2.5: must be an integer"
    ]
    assert schema.problems(_set(params, "grasp.camera.fov_deg", ["wide"]), defaults) == [
        'grasp.camera.fov_deg=["wide"]: must be a list of numbers'
    ]
    assert schema.problems(_set(params, "grasp.studies.dose.enabled", "yes"), defaults) == [
        "grasp.studies.dose.enabled=yes: must be a boolean"
    ]
    # Physical units by suffix: a whole-number default in degrees takes a decimal too.
    assert schema.problems(_set(params, "grasp.dynamic_margin_mm", 30.5), defaults) == []


def test_every_rule_names_a_key_of_the_configuration() -> None:
    """A rule whose key was renamed in conf/ would check nothing: each must match a key."""
    import fnmatch

    keys = list(_leaf_keys(schema.defaults()))
    for pattern in schema.RULES:
        assert any(fnmatch.fnmatchcase(key, pattern) for key in keys), pattern


def _leaf_keys(tree: Any, prefix: str = "") -> Any:
    for name, value in tree.items():
        key = f"{prefix}{name}"
        yield key
        if isinstance(value, dict):
            yield from _leaf_keys(value, f"{key}.")


def _mutations(params: dict[str, Any], count: int, seed: int) -> list[tuple[str, str, Any]]:
    """`count` random (kind, key, mutated params): delete, rename, wrong type, out of range."""
    rng = random.Random(seed)
    keys = [key for key in _leaf_keys(params)]
    ranged = [
        key
        for key in keys
        if any(rule.low is not None for rule in schema._rules(key))
        and not isinstance(_get(params, key), dict | list)
    ]
    typed = [key for key in keys if _get(schema.defaults(), key) is not None]
    out = []
    while len(out) < count:
        kind = rng.choice(["delete", "rename", "wrong type", "out of range"])
        key = rng.choice(
            ranged if kind == "out of range" else typed if kind == "wrong type" else keys
        )
        *parents, leaf = key.split(".")
        mutated = copy.deepcopy(params)
        node = mutated
        for part in parents:
            node = node[part]
        if kind == "delete":
            del node[leaf]
        elif kind == "rename":
            node[leaf + rng.choice(["s", "_", "x"])] = node.pop(leaf)
        elif kind == "wrong type":
            value = node[leaf]
            node[leaf] = 1.5 if isinstance(value, str | dict | list) or value is None else "x"
        else:
            rule = next(rule for rule in schema._rules(key) if rule.low is not None)
            node[leaf] = rule.low - 1
        out.append((kind, key, mutated))
    return out


def _get(tree: Any, key: str) -> Any:
    for part in key.split("."):
        tree = tree[part]
    return tree


FUZZ_COUNT = 400


def test_fuzz_every_mutation_of_params_is_one_line_naming_its_key() -> None:
    params = _params()
    for kind, key, mutated in _mutations(params, FUZZ_COUNT, seed=24):
        with pytest.raises(ValueError) as error:
            schema.check(mutated)
        line = str(error.value)
        assert "\n" not in line, (kind, key, line)
        assert line.startswith(f"params.yaml: {key}"), (kind, key, line)


def test_a_queued_experiment_that_lost_its_profile_is_refused(tmp_path: Path) -> None:
    workspace = tmp_path / "params.yaml"
    workspace.write_text(yaml.safe_dump({"profile": {"name": "smoke"}}))
    check_queued_profile("smoke", workspace)
    with pytest.raises(ValueError, match="queue with `-S profile=smoke` too"):
        check_queued_profile("full", workspace)


def _stage(args: list[str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, *args], cwd=cwd, capture_output=True, text=True, timeout=300
    )


def test_a_stage_refuses_a_bad_parameter_before_touching_a_file(tmp_path: Path) -> None:
    """Both entries, ``--params`` (what DVC runs) and Hydra, print one line and exit 1."""
    bad = tmp_path / "params.yaml"
    bad.write_text(yaml.safe_dump(_set(_params(), "segmentation.folds", 1)))
    before = sorted(tmp_path.rglob("*"))
    script = str(REPO / "stages/segment_proposed.py")
    dvc_mode = _stage([script, "--params", "params.yaml"], tmp_path)
    assert dvc_mode.returncode == 1
    assert dvc_mode.stderr.strip().splitlines()[-1] == (
        "segment_proposed: error: params.yaml: segmentation.folds=1: must be an integer >= 2"
    )
    assert sorted(tmp_path.rglob("*")) == before
    hydra_mode = _stage(
        [script, "segmentation.folds=abc", f"hydra.run.dir={tmp_path}/job"], tmp_path
    )
    assert hydra_mode.returncode == 1
    assert (
        hydra_mode.stderr.strip()
        .splitlines()[-1]
        .endswith("segmentation.folds=abc: must be an integer >= 2")
    )

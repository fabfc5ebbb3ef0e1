"""dvc.yaml as the contract: where a stage writes under Hydra, and the view of its own config."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml
from omegaconf import OmegaConf
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, ReadonlyConfigError

from rsn.pipeline.config import PARAMS
from rsn.pipeline.stagespec import (
    DVC_YAML,
    StageSpec,
    place_paths,
    stage_params,
    stage_view,
    staged_inputs,
)

STAGES = list(yaml.safe_load(DVC_YAML.read_text())["stages"])
WORKSPACE = Path("/repo")
JOB = Path("/runs/multirun/3")


def _params() -> dict:
    return yaml.safe_load(PARAMS.read_text())


def test_an_output_folder_moves_but_an_input_defined_inside_it_stays() -> None:
    spec = StageSpec.load("grasp_analyse")
    placed = place_paths(_params()["paths"], spec, workspace=WORKSPACE, job_dir=JOB)
    assert placed["grasp_metrics"] == str(JOB / "reports/grasp/metrics.json")
    assert placed["grasp_reports"] == str(JOB / "reports/grasp")
    assert placed["grasp_figures"] == str(JOB / "reports/grasp/figures")
    # grasp_sigma = ${.grasp_reports}/sigma.json is a dep: it is read where DVC keeps it.
    assert placed["grasp_sigma"] == str(WORKSPACE / "reports/grasp/sigma.json")
    assert placed["grasp_traces"] == str(WORKSPACE / "data/grasp/traces")


@pytest.mark.parametrize("stage", STAGES)
def test_under_hydra_every_out_of_every_stage_lies_in_the_job_folder(stage: str) -> None:
    spec = StageSpec.load(stage)
    placed = place_paths(_params()["paths"], spec, workspace=WORKSPACE, job_dir=JOB)
    for out in spec.expand(spec.outs, placed):
        assert Path(out).is_relative_to(JOB), f"{stage}: {out}"
    staged = staged_inputs(_params()["paths"], spec, workspace=WORKSPACE, job_dir=JOB)
    copies = {str(copy) for _, copy in staged}
    for source, _ in staged:
        assert source.is_relative_to(WORKSPACE), f"{stage}: copies {source} from outside"
    for dep in spec.expand(spec.deps, placed):
        if Path(dep).is_relative_to(JOB):
            assert dep in copies, f"{stage} would read {dep} from its job folder"


def test_an_input_inside_an_output_folder_is_copied_from_the_workspace() -> None:
    spec = StageSpec.load("segment_report")
    staged = staged_inputs(_params()["paths"], spec, workspace=WORKSPACE, job_dir=JOB)
    assert staged == [
        (
            WORKSPACE / "reports/segmentation/proposed.json",
            JOB / "reports/segmentation/proposed.json",
        )
    ]
    assert staged_inputs(_params()["paths"], spec, workspace=WORKSPACE, job_dir=None) == []


def test_params_mode_leaves_every_path_as_dvc_wrote_it() -> None:
    paths = _params()["paths"]
    spec = StageSpec.load("segment_report")
    assert place_paths(paths, spec, workspace=WORKSPACE, job_dir=None) == paths


def test_an_absolute_output_inside_the_workspace_is_refused() -> None:
    paths = {**_params()["paths"], "raw": "/repo/data/raw"}
    with pytest.raises(ValueError, match="paths.raw=/repo/data/raw is an output of stage download"):
        place_paths(paths, StageSpec.load("download"), workspace=WORKSPACE, job_dir=JOB)
    paths["raw"] = "/elsewhere/raw"
    placed = place_paths(paths, StageSpec.load("download"), workspace=WORKSPACE, job_dir=JOB)
    assert placed["raw"] == "/elsewhere/raw"


def test_the_view_holds_the_listed_keys_only_read_only(tmp_path: Path) -> None:
    dvc_yaml = tmp_path / "dvc.yaml"
    dvc_yaml.write_text(
        yaml.safe_dump(
            {
                "stages": {
                    "toy": {
                        "cmd": "python stages/toy.py --params params.yaml",
                        "params": [
                            "seed",
                            "grasp.rig",
                            "grasp.rig.disc_mass",
                            {"params.yaml": ["augment.recognition.use"]},
                        ],
                        "outs": ["${paths.grasp_metrics}"],
                    }
                }
            }
        )
    )
    spec = StageSpec.load("toy", dvc_yaml)
    config = _params()
    view = stage_view(config, spec, config["paths"])
    assert view.seed == config["seed"] and view.jobs == config["jobs"]
    assert OmegaConf.to_container(view.grasp.rig) == config["grasp"]["rig"]
    assert view.augment.recognition.use == config["augment"]["recognition"]["use"]
    assert set(view) == {"paths", "tracking", "jobs", "executor", "seed", "grasp", "augment"}
    with pytest.raises(ConfigAttributeError):
        _ = view.grasp.trials_per_instrument  # in params.yaml, not listed
    with pytest.raises(ConfigKeyError):
        _ = view["profile"]
    with pytest.raises(KeyError):
        _ = OmegaConf.to_container(view.augment.recognition)["pca_sigma"]
    with pytest.raises(ReadonlyConfigError):
        view.seed = 3
    assert stage_params(view) == {
        "seed": config["seed"],
        "grasp": {"rig": config["grasp"]["rig"]},
        "augment": {"recognition": {"use": config["augment"]["recognition"]["use"]}},
    }


def test_a_listed_key_missing_from_the_config_is_an_error(tmp_path: Path) -> None:
    dvc_yaml = tmp_path / "dvc.yaml"
    dvc_yaml.write_text(yaml.safe_dump({"stages": {"toy": {"cmd": "x", "params": ["grasp.nope"]}}}))
    with pytest.raises(ValueError, match="stage toy lists param 'grasp.nope'"):
        stage_view(_params(), StageSpec.load("toy", dvc_yaml), {})
    with pytest.raises(ValueError, match="no stage 'other'"):
        StageSpec.load("other", dvc_yaml)

"""The four recognition stages end to end on a tiny synthetic store (smoke profile), each on
its own dvc.yaml view of the configuration."""

import json

import numpy as np
import pandas as pd
import pytest

from rsn.recognition import (
    recognize_evaluate,
    recognize_features,
    recognize_robustness,
    recognize_search,
)

CLASSIFIERS = {"linear_svm", "rbf_svm", "decision_tree", "random_forest", "adaboost"}


def test_stages_end_to_end(stage_config, tiny_store, tmp_path):
    def cfg(stage, *overrides):
        return stage_config(stage, f"paths.recognition_regenerated={tiny_store}", *overrides)

    features = recognize_features.run(cfg("recognize_features"))
    reports = tmp_path / "reports" / "recognition"
    described = json.loads((reports / "features.json").read_text())
    assert described["images"] == 80 and described["not_found"] == 0
    # Smoke: HOG 48x40 -> 5x4 blocks; EFD 3 harmonics x 4; ROI-HOG 24x48 -> 2x5 blocks.
    assert described["feature_dims"] == {"hog": 5 * 4 * 36, "efd": 12, "roi_hog": 2 * 5 * 36}
    assert (reports / "figures" / "figure10.png").stat().st_size > 10_000
    assert features["metrics"]["recognition_features"]["images"] == 80

    result = recognize_evaluate.run(cfg("recognize_evaluate"))
    metrics = json.loads((reports / "metrics.json").read_text())
    assert metrics["cv"]["kind"] == "grouped" and metrics["cv"]["folds"] == 2
    assert set(metrics["accuracy"]) == {"hog", "efd", "roi_hog"}
    for by_classifier in metrics["accuracy"].values():
        assert set(by_classifier) == CLASSIFIERS
        for stats in by_classifier.values():
            assert 0 <= stats["mean"] <= 1 and stats["std"] >= 0
            low, high = stats["ci"]["low"], stats["ci"]["high"]
            assert 0 <= low <= high <= 1
    # The synthetic instruments differ only in shape: the ROI features must see it.
    assert metrics["per_feature"]["roi_hog"]["maximum"] >= 0.9
    assert np.array(metrics["best"]["confusion"]).sum() == 80
    assert set(metrics["paired"]) == CLASSIFIERS  # every classifier, not only the winner
    best = metrics["best"]["classifier"]
    paired = metrics["paired"][best]
    assert paired["roi_hog_minus_hog"] == pytest.approx(
        metrics["accuracy"]["roi_hog"][best]["mean"] - metrics["accuracy"]["hog"][best]["mean"]
    )
    assert 0 < paired["roi_hog_minus_hog_p"] <= 1
    distance = metrics["instrument_distance"]
    assert distance["same_original"] < distance["other_class"]
    confusion = pd.read_csv(reports / "confusion.csv")
    assert list(confusion.columns) == ["actual", "predicted"] and len(confusion) == 80
    assert result["metrics"]["recognition"]["best"]["mean"] == metrics["best"]["mean"]
    for name in ("figure14.png", "confusion.png"):
        assert (reports / "figures" / name).is_file()
    again = recognize_evaluate.run(cfg("recognize_evaluate"))
    assert again["metrics"] == result["metrics"]  # fixed seeds: same numbers

    recognize_search.run(cfg("recognize_search"))
    search = json.loads((reports / "search.json").read_text())
    assert set(search["validation_accuracy"]) == {"hog", "efd", "roi_hog"}
    assert search["split"]["fit_images"] + search["split"]["validation_images"] < 80

    recognize_robustness.run(cfg("recognize_robustness"))
    robustness = json.loads((reports / "robustness.json").read_text())
    assert robustness["images"] == 20 and robustness["groups"] == 20  # 1 per original
    assert set(robustness["methods"]) == {"robust", "chromatic"}
    assert len(robustness["chosen"]["per_fold"]) == 2
    grid = cfg("recognize_robustness").recognition.robustness.perturbations
    for table in (*robustness["methods"].values(), robustness["chosen"]):
        assert set(table["cells"]) == set(grid)
        assert table["clean"]["agreement"] == 1.0
        for by_strength in table["cells"].values():
            for cell in by_strength.values():
                assert 0 <= cell["accuracy"] <= 1 and 0 <= cell["agreement"] <= 1
                # Every image is right, wrong or not found.
                right = round(cell["accuracy"] * robustness["images"])
                assert right + cell["wrong"] + cell["not_found"] == robustness["images"]
    # Synthetic pads: the padding-aware model is untouched by a replicated border.
    robust = robustness["methods"]["robust"]
    assert robust["cells"]["pad_replicate"]["20"]["agreement"] == 1.0
    # The lighting cells are in the grid, and the goal names the worst of them.
    assert {"shadow_hard", "shadow_soft", "gradient", "specular", "colour_temp"} <= set(grid)
    assert robust["goal"]["lighting_middle_worst"]["kind"] in grid
    assert (reports / "figures" / "robustness.png").stat().st_size > 10_000
    # The worker count never changes what the stage writes.
    written = (reports / "robustness.json").read_text()
    recognize_robustness.run(cfg("recognize_robustness", "jobs=1"))
    assert (reports / "robustness.json").read_text() == written


def test_a_missing_store_is_a_clear_error(stage_config, tmp_path):
    cfg = stage_config("recognize_features", f"paths.recognition_regenerated={tmp_path / 'no'}")
    with pytest.raises(ValueError, match="not an image store"):
        recognize_features.run(cfg)
    with pytest.raises(ValueError, match="expected 'published' or 'regenerated'"):
        recognize_features.run(stage_config("recognize_features", "augment.recognition.use=other"))


def test_robustness_needs_the_search(stage_config, tmp_path):
    with pytest.raises(ValueError, match="run stage recognize_search first"):
        recognize_robustness.run(stage_config("recognize_robustness"))

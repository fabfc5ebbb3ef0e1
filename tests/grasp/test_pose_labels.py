"""The hand labels of the real piles: read with clear errors, judged against the call."""

import numpy as np
import pandas as pd
import pytest

from rsn.grasp.grasp_pose_figure import pose_accuracy, read_labels

PILES = pd.DataFrame(
    {"original": [1, 1, 2, 2], "pile": [1, 2, 1, 2], "sigma_h": [0.01, 0.05, 0.02, 0.08]}
)


def _write(tmp_path, text):
    path = tmp_path / "labels.csv"
    path.write_text("original,pile,standing,certain\n" + text)
    return path


def test_the_call_is_judged_at_both_thresholds(tmp_path):
    labels = read_labels(_write(tmp_path, "1,1,0,1\n1,2,1,1\n2,1,0,0\n2,2,1,1\n"), PILES)
    real = pose_accuracy(labels, sigma_ref=0.03, ideal_sigma_ref=0.015, camera="kinect")
    # At 0.03 every pile is called right; at 0.015 pile (2, 1) (0.02, flat) is called standing.
    assert real["camera"]["accuracy"] == 1.0 and real["camera"]["called_standing"] == 2
    assert real["ideal"]["accuracy"] == 0.75 and real["ideal"]["called_standing"] == 3
    assert real["ideal"]["accuracy_certain"] == 1.0  # the wrong call is the uncertain label
    assert real["auc"] == 1.0 and (real["n"], real["standing"], real["certain"]) == (4, 2, 3)
    low, high = real["ideal"]["interval"].values()
    assert low < 0.75 < high < 1.0


def test_the_area_under_the_curve_sees_a_reversed_order(tmp_path):
    labels = read_labels(_write(tmp_path, "1,1,1,1\n1,2,0,1\n"), PILES)
    real = pose_accuracy(labels, sigma_ref=0.03, ideal_sigma_ref=0.03, camera="ideal")
    assert real["auc"] == 0.0 and real["ideal"]["accuracy"] == 0.0
    assert real["camera"] == {"model": "ideal", **real["ideal"]}


@pytest.mark.parametrize(
    "text, message",
    [
        ("1,1,2,1\n", "row 2: standing=2: must be 0 or 1"),
        ("1,1,0,1\n1,2,yes,1\n", "row 3: standing=.yes.: must be 0 or 1"),
        ("1,1,0,1\n1,1,1,1\n", "row 3: pile listed twice"),
        ("1,1,0,1\n2,3,0,1\n", "row 3: original 2 has no pile 3"),
        ("3,1,0,1\n", "labels.csv: no label of an original in the segmentation set"),
    ],
)
def test_a_bad_label_file_names_its_row(tmp_path, text, message):
    with pytest.raises(ValueError, match=message):
        read_labels(_write(tmp_path, text), PILES)


def test_a_missing_file_or_column_is_named(tmp_path):
    with pytest.raises(ValueError, match="labels.csv: missing"):
        read_labels(tmp_path / "labels.csv", PILES)
    (tmp_path / "labels.csv").write_text("original,pile,standing\n1,1,0\n")
    with pytest.raises(ValueError, match="no column 'certain'"):
        read_labels(tmp_path / "labels.csv", PILES)


def test_the_committed_labels_are_60_distinct_piles_labelled_0_or_1():
    labels = pd.read_csv("labels/real_pile_poses.csv")
    assert len(labels) == 60 and not labels.duplicated(["original", "pile"]).any()
    assert set(np.unique(labels[["standing", "certain"]])) <= {0, 1}


def test_labels_of_originals_outside_the_set_are_left_out(tmp_path):
    """A profile's subset of the dataset (smoke: originals 1-6) keeps the labels it can judge;
    a bad pile after a left-out row is still named by its row in the file."""
    labels = read_labels(_write(tmp_path, "3,1,0,1\n1,2,1,1\n7,4,0,1\n2,2,1,1\n"), PILES)
    assert list(zip(labels["original"], labels["pile"], strict=True)) == [(1, 2), (2, 2)]
    with pytest.raises(ValueError, match="row 4: original 2 has no pile 5"):
        read_labels(_write(tmp_path, "3,1,0,1\n1,2,1,1\n2,5,0,1\n"), PILES)

"""Grouped CV, summaries, confusion matrix, the search split; bad folds."""

import numpy as np
import pytest

from rsn.recognition.classifiers import CLASSIFIERS, make_classifier
from rsn.recognition.evaluation import (
    NOT_FOUND,
    confusion_matrix,
    cross_validate,
    fit_predict,
    grouped_folds,
    instrument_distances,
    missing_test_classes,
    search_split,
    summarise,
)


def _dataset(classes=3, groups_per_class=5, per_group=4, seed=0):
    rng = np.random.default_rng(seed)
    labels = np.repeat(np.arange(classes), groups_per_class * per_group)
    groups = np.repeat(np.arange(classes * groups_per_class), per_group)
    features = rng.normal(0, 1, (len(labels), 6)) + 4 * np.eye(classes, 6)[labels]
    return features, labels, groups


def test_grouped_folds_never_split_a_group_and_cover_everything():
    _, labels, groups = _dataset()
    splits = grouped_folds(labels, groups, folds=5, seed=1)
    tested = np.concatenate([test for _, test in splits])
    assert sorted(tested) == list(range(len(labels)))
    for train, test in splits:
        assert not set(groups[train]) & set(groups[test])
    again = grouped_folds(labels, groups, folds=5, seed=1)
    assert all((a[1] == b[1]).all() for a, b in zip(splits, again, strict=True))


def test_a_training_split_missing_a_class_is_refused():
    _, labels, groups = _dataset()
    labels = labels.copy()
    labels[groups == 0] = 3  # class 3 lives in one group only
    with pytest.raises(ValueError, match=r"training split has no sample of class \[3\]"):
        grouped_folds(labels, groups, folds=5, seed=1)


def test_too_few_groups_are_refused():
    _, labels, groups = _dataset(groups_per_class=1)
    with pytest.raises(ValueError, match="3 groups cannot fill 5 grouped folds"):
        grouped_folds(labels, groups, folds=5, seed=1)


def test_a_test_fold_missing_a_class_is_reported():
    _, labels, groups = _dataset(groups_per_class=2)
    splits = grouped_folds(labels, groups, folds=3, seed=0)
    missing = missing_test_classes(labels, splits)
    assert missing  # 2 groups per class cannot reach 3 test folds
    for fold, absent in missing.items():
        assert not set(absent) & set(labels[splits[fold][1]])


def test_cross_validate_separable_features_and_summary():
    features, labels, groups = _dataset()
    splits = grouped_folds(labels, groups, folds=5, seed=0)
    scores = cross_validate(
        {"good": features, "noise": np.random.default_rng(1).normal(size=features.shape)},
        labels,
        splits,
        classifiers=["linear_svm", "decision_tree"],
        seed=0,
        jobs=1,
    )
    summary = summarise(scores)
    assert summary["accuracy"]["good"]["linear_svm"]["mean"] == 1.0
    assert summary["accuracy"]["noise"]["linear_svm"]["mean"] < 0.7
    folds = summary["accuracy"]["good"]["decision_tree"]["folds"]
    tree = summary["accuracy"]["good"]["decision_tree"]
    assert tree["std"] == pytest.approx(np.std(folds, ddof=1))
    means = [summary["accuracy"]["noise"][c]["mean"] for c in ("linear_svm", "decision_tree")]
    assert summary["per_feature"]["noise"] == {"average": np.mean(means), "maximum": max(means)}
    assert summary["best"]["feature"] == "good"


def test_unfound_images_are_not_trained_on_and_count_as_errors():
    features, labels, groups = _dataset()
    features = features.copy()
    features[::7] = np.nan
    train, test = np.arange(0, 40), np.arange(40, 60)
    predicted = fit_predict("rbf_svm", features, labels, train, test, random_state=0)
    unfound = ~np.isfinite(features[test]).all(axis=1)
    assert (predicted[unfound] == NOT_FOUND).all()
    assert (predicted[~unfound] != NOT_FOUND).all()


def test_confusion_matrix_counts_not_found_in_its_own_column():
    labels = np.array([0, 0, 1, 1, 2])
    predicted = np.array([0, 1, 1, NOT_FOUND, 2])
    matrix = confusion_matrix(labels, predicted, n_classes=3)
    np.testing.assert_array_equal(matrix, [[1, 1, 0, 0], [0, 1, 0, 1], [0, 0, 1, 0]])


def test_every_classifier_standardises_on_the_training_rows_only():
    features, labels, _ = _dataset()
    for name in CLASSIFIERS:
        model = make_classifier(name, random_state=0).fit(features[:30] * 10 + 5, labels[:30])
        scaler = model.named_steps["standardise"]
        np.testing.assert_allclose(scaler.mean_, (features[:30] * 10 + 5).mean(axis=0))
    with pytest.raises(ValueError, match="unknown classifier"):
        make_classifier("knn", random_state=0)


def test_search_split_stays_inside_the_training_folds():
    _, labels, groups = _dataset(groups_per_class=10)
    fit, validation = search_split(
        labels, groups, folds=5, outer_fold=2, validation_fraction=0.25, seed=3
    )
    _, test = grouped_folds(labels, groups, folds=5, seed=3)[2]
    assert not set(fit) & set(test) and not set(validation) & set(test)
    assert not set(groups[fit]) & set(groups[validation])
    assert len(validation) == pytest.approx(0.25 * (len(fit) + len(validation)), rel=0.35)
    with pytest.raises(ValueError, match="outer_fold=5"):
        search_split(labels, groups, folds=5, outer_fold=5, validation_fraction=0.25, seed=3)


def test_the_array_rbf_predictor_agrees_with_the_pipeline():
    from rsn.recognition.classifiers import RbfOvrPredictor

    features, labels, _ = _dataset(classes=4, seed=2)
    noisy = features + np.random.default_rng(3).normal(0, 1.5, features.shape)
    # Each column 50 times, jittered: past PRECOMPUTE_MIN_DIMS, the shared-kernel machines too.
    long = np.repeat(noisy, 50, axis=1)
    long += np.random.default_rng(4).normal(0, 0.3, long.shape)
    for rows in (noisy, long):
        model = make_classifier("rbf_svm", random_state=0).fit(rows[::2], labels[::2])
        fast = RbfOvrPredictor(model)
        expected = model.predict(rows[1::2])
        assert 0.3 < np.mean(expected == labels[1::2]) < 1.0  # a boundary to get right
        assert [fast.predict_one(x) for x in rows[1::2]] == expected.tolist()
    with pytest.raises(ValueError, match="rbf_svm"):
        RbfOvrPredictor(make_classifier("linear_svm", random_state=0).fit(noisy, labels))


def test_instrument_distances_tell_variants_from_originals_and_classes():
    features, labels, groups = _dataset(classes=3, groups_per_class=4, per_group=5)
    rng = np.random.default_rng(4)
    # Each group a tight cloud about its own centre, each class a wider cloud of groups.
    centres = rng.normal(0, 1, (12, 6)) + 6 * np.eye(3, 6)[np.arange(12) // 4]
    points = centres[groups] + rng.normal(0, 0.1, features.shape)
    points[3] = np.nan  # an image without the feature is left out
    distance = instrument_distances(points, labels, groups)
    assert distance["same_original"] < distance["same_class_other_original"]
    assert distance["same_class_other_original"] < distance["other_class"]


@pytest.mark.parametrize("dims", [12, 300])
@pytest.mark.parametrize("kernel", ["linear", "rbf"])
def test_the_svms_predict_as_libsvm_one_vs_rest_does(kernel, dims):
    # 300 dimensions: the shared kernel matrix; 12: libsvm's own kernel.
    from sklearn.multiclass import OneVsRestClassifier
    from sklearn.pipeline import Pipeline
    from sklearn.preprocessing import StandardScaler
    from sklearn.svm import SVC

    rng = np.random.default_rng(5)
    labels = rng.integers(0, 4, 240)
    features = rng.normal(0, 1, (240, dims)) + 0.5 * np.eye(4, dims)[labels] * np.sqrt(dims)
    features += rng.normal(0, 2.0, features.shape)  # overlapping classes: a boundary to get right
    train, test = np.arange(0, 240, 2), np.arange(1, 240, 2)
    reference = Pipeline(
        [("scale", StandardScaler()), ("svm", OneVsRestClassifier(SVC(kernel=kernel)))]
    ).fit(features[train], labels[train])
    model = make_classifier(f"{kernel}_svm", random_state=0).fit(features[train], labels[train])
    assert model.named_steps["classify"].precomputed_ == (dims >= 256)
    expected = reference.predict(features[test])
    assert 0.3 < np.mean(expected == labels[test]) < 1.0
    np.testing.assert_array_equal(model.predict(features[test]), expected)
    np.testing.assert_allclose(
        model.decision_function(features[test]),
        reference.decision_function(features[test]),
        atol=1e-9,
    )

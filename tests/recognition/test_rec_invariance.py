"""No feature may see the image's size: each class of the real set has its own image size."""

import cv2
import numpy as np
import pytest
from conftest import CLASS_SIZES, pad_image

from rsn.recognition.chain import FEATURES, describe
from rsn.recognition.classifiers import make_classifier
from rsn.recognition.evaluation import cross_validate, grouped_folds, summarise
from rsn.recognition.extract import stack_features
from rsn.recognition.settings import ChainSettings


@pytest.fixture
def params(compose_config):
    return ChainSettings.from_config(compose_config().recognition)


def _reframe(image, crop, pad_px):
    """`image` cut by ``crop = (top, bottom, left, right)`` px, then framed by `pad_px` of pad.

    The pad colour is the median of the image's pad near its border, as if the camera had seen
    a little more (or less) of the pad.
    """
    top, bottom, left, right = crop
    height, width = image.shape[:2]
    cut = image[top : height - bottom, left : width - right]
    colour = np.median(np.concatenate([cut[8:-8, 8], cut[8:-8, -9]]), axis=0)
    framed = cv2.copyMakeBorder(
        cut, *[pad_px] * 4, cv2.BORDER_CONSTANT, value=[float(v) for v in colour]
    )
    return np.ascontiguousarray(framed)


def test_classes_that_differ_only_in_image_size_are_not_separable(params):
    # One instrument for every class, each class at the real set's image size for that class.
    rng = np.random.default_rng(0)
    images, labels, groups = [], [], []
    for cls, (height, width) in enumerate(CLASS_SIZES):
        for group in range(4):
            for _ in range(3):
                angle = float(rng.uniform(0, 360))
                images.append(pad_image(height, width, 2, angle_deg=angle, seed=len(images)))
                labels.append(cls)
                groups.append(cls * 10 + group)
    labels, groups = np.array(labels), np.array(groups)
    features = stack_features([describe(image, params) for image in images])
    splits = grouped_folds(labels, groups, folds=4, seed=0)
    summary = summarise(
        cross_validate(features, labels, splits, classifiers=["rbf_svm"], seed=0, jobs=1)
    )
    for feature in FEATURES:
        # Chance is 0.2; 60 images leave room for luck, not for a size cue (that gives ~1.0).
        assert summary["accuracy"][feature]["rbf_svm"]["mean"] < 0.5, feature


def test_reframing_the_border_leaves_real_predictions_unchanged(raw_root, params):
    folder = next(raw_root.rglob("instrument_recognition_dataset")) / "images"

    def load(cls, original, variant):
        return cv2.imread(str(folder / f"{cls}_{32 * original + variant}.jpg"))

    # Unrotated variants (0: as shot, 1: its PCA-lit copy) of 4 originals per class to train,
    # 2 other originals per class to test.
    train = [(c, o, v) for c in range(5) for o in range(4) for v in (0, 1)]
    test = [(c, o, 0) for c in range(5) for o in (10, 15)]
    train_features = stack_features([describe(load(*key), params) for key in train])
    labels = np.array([c for c, _, _ in train])
    models = {
        name: make_classifier("rbf_svm", random_state=0).fit(train_features[name], labels)
        for name in FEATURES
    }
    changed = dict.fromkeys(FEATURES, 0)
    trials = 0
    for key in test:
        image = load(*key)
        reference = describe(image, params)
        for crop, pad_px in (((4, 4, 4, 4), 0), ((2, 5, 6, 3), 0), ((4, 4, 4, 4), 6)):
            reframed = describe(_reframe(image, crop, pad_px), params)
            trials += 1
            if len(set(crop)) == 1:
                # The canvas lies inside every image by more than a symmetric reframing: HOG is
                # unchanged to the bit (an asymmetric one moves the centre by a pixel).
                np.testing.assert_array_equal(reframed.features["hog"], reference.features["hog"])
            for name, model in models.items():
                before = model.predict(reference.features[name][None])[0]
                after = model.predict(reframed.features[name][None])[0]
                changed[name] += int(before != after)
    # An asymmetric cut moves HOG's canvas by a pixel, and EFD / ROI-HOG re-estimate the pad
    # from the new picture, so their foreground may move by a pixel: a size cue would flip most
    # predictions of this small model (40 training images), a pixel flips a borderline one.
    # Measured: HOG 2, EFD 3 (ring) or 4 (robust), ROI-HOG 0 of 30.
    for name in FEATURES:
        assert changed[name] <= trials // 6, (name, changed[name], trials)


def test_describe_computes_only_the_features_asked_for(params):
    image = pad_image(236, 300, 1, angle_deg=30)
    full = describe(image, params)
    for name in FEATURES:
        alone = describe(image, params, features=(name,))
        assert np.array_equal(alone.features[name], full.features[name])
        assert all(np.isnan(alone.features[other]).all() for other in FEATURES if other != name)
    with pytest.raises(ValueError, match="unknown features"):
        describe(image, params, features=("sift",))

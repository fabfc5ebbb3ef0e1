"""Codebooks (eq. 1-3), eq. 5 by weighted backprojection, and the codebook file."""

import cv2
import numpy as np
import pytest

from rsn.segmentation.backprojection import (
    hue_saturation_index,
    log_likelihood_ratio,
    log_ratio_table,
    mask_histogram,
    segment_frame,
)
from rsn.segmentation.codebook import (
    Codebook,
    fingerprint,
    fit_codebook,
    load_codebooks,
    save_codebooks,
)

FIT = {
    "components": 2,
    "covariance_type": "diag",
    "reg_covar": 1e-3,
    "max_iter": 100,
    "fit_patches": None,
}


def _two_cluster_patches(rng, sizes=(300, 100), bins=((10 << 8) | 200, (90 << 8) | 40)):
    features = np.concatenate(
        [rng.normal(0, 0.1, (sizes[0], 106)), rng.normal(5, 0.1, (sizes[1], 106))]
    )
    hue_saturation = np.concatenate(
        [np.full((n, 256), b, np.uint16) for n, b in zip(sizes, bins, strict=True)]
    )
    colors = np.concatenate(
        [np.full((n, 16, 16, 3), 40 * (i + 1), np.uint8) for i, n in enumerate(sizes)]
    )
    return features, hue_saturation, colors


def test_components_weights_and_histograms_follow_the_clusters():
    features, hue_saturation, colors = _two_cluster_patches(np.random.default_rng(0))
    book = fit_codebook(features, hue_saturation, colors, prior=0.25, seed=3, name="test", **FIT)
    big = int(np.argmax(book.weights))
    np.testing.assert_allclose(sorted(book.weights), [0.25, 0.75], atol=1e-6)
    assert book.histograms.shape == (2, 256, 256)
    np.testing.assert_allclose(book.histograms.sum((1, 2)), 1.0, rtol=1e-6)
    assert book.histograms[big][10, 200] == pytest.approx(1.0)
    assert book.histograms[1 - big][90, 40] == pytest.approx(1.0)
    assert book.mean_patches[big].mean() == 40 and book.prior == 0.25
    np.testing.assert_allclose(book.likelihood_table()[10, 200], book.weights[big], rtol=1e-6)


def test_fitting_on_a_subsample_still_assigns_every_patch():
    features, hue_saturation, colors = _two_cluster_patches(np.random.default_rng(1))
    book = fit_codebook(
        features, hue_saturation, colors, prior=0.5, seed=3, name="t", **{**FIT, "fit_patches": 50}
    )
    np.testing.assert_allclose(book.histograms.sum((1, 2)), 1.0, rtol=1e-6)


def test_too_few_patches_is_an_error():
    features, hue_saturation, colors = _two_cluster_patches(np.random.default_rng(0), sizes=(1, 0))
    with pytest.raises(ValueError, match="fold 3 foreground: 1 training patches, need at least 2"):
        fit_codebook(
            features, hue_saturation, colors, prior=1.0, seed=0, name="fold 3 foreground", **FIT
        )


def _random_book(rng, components=3, prior=0.5):
    histograms = rng.random((components, 256, 256)).astype(np.float32) ** 8
    histograms /= histograms.sum((1, 2), keepdims=True)
    weights = rng.dirichlet(np.ones(components))
    return Codebook(weights, histograms, prior, np.zeros((components, 16, 16, 3), np.uint8))


def test_ratio_equals_eq5_with_one_backprojection_per_component():
    rng = np.random.default_rng(4)
    fg, bg = _random_book(rng, prior=0.3), _random_book(rng, prior=0.7)
    color = rng.integers(0, 256, (37, 53, 3), dtype=np.uint8)
    hsv = cv2.cvtColor(color, cv2.COLOR_BGR2HSV_FULL)
    hue, sat = hsv[..., 0], hsv[..., 1]

    def mixture(book):  # eq. 4: the weighted sum of K separate backprojections
        return sum(
            w * book.histograms[k][hue, sat].astype(np.float64) for k, w in enumerate(book.weights)
        )

    epsilon = 1e-9
    expected = np.log10((0.3 * mixture(fg) + epsilon) / (0.7 * mixture(bg) + epsilon))
    table = log_ratio_table(fg, bg, epsilon=epsilon)
    np.testing.assert_allclose(log_likelihood_ratio(color, table), expected, rtol=1e-9, atol=1e-9)


def test_unseen_bins_are_neutral_and_one_sided_bins_are_finite():
    fg = Codebook(
        np.ones(1), np.zeros((1, 256, 256), np.float32), 0.5, np.zeros((1, 16, 16, 3), np.uint8)
    )
    fg.histograms[0, 3, 4] = 1.0
    bg = Codebook(
        np.ones(1), np.zeros((1, 256, 256), np.float32), 0.5, np.zeros((1, 16, 16, 3), np.uint8)
    )
    bg.histograms[0, 7, 7] = 1.0
    table = log_ratio_table(fg, bg, epsilon=1e-9)
    assert table[0, 0] == 0.0 and np.isfinite(table).all()
    assert table[3, 4] > 8 and table[7, 7] < -8


def test_real_time_segmentation_is_the_thresholded_ratio_inside_the_mayo():
    rng = np.random.default_rng(5)
    table = log_ratio_table(_random_book(rng), _random_book(rng), epsilon=1e-9)
    color = rng.integers(0, 256, (60, 80, 3), dtype=np.uint8)
    mayo = np.zeros((60, 80), np.uint8)
    mayo[10:50, 5:70] = 255
    rho = float(np.median(table))
    mask = segment_frame(color, mask_histogram(table, rho), mayo)
    expected = (log_likelihood_ratio(color, table) > rho) & (mayo > 0)
    np.testing.assert_array_equal(mask > 0, expected)
    assert 0 < expected.mean() < 1


def test_hue_saturation_index_of_known_colours():
    color = np.array([[[0, 0, 255], [255, 255, 255]]], np.uint8)  # red, white
    np.testing.assert_array_equal(hue_saturation_index(color), [[(0 << 8) | 255, 0]])


def test_codebook_file_roundtrip_and_foreign_config(tmp_path):
    rng = np.random.default_rng(6)
    folds = [(_random_book(rng), _random_book(rng)) for _ in range(2)]
    stamp = fingerprint({"components": 3, "seed": 1})
    path = tmp_path / "books.npz"
    save_codebooks(path, folds, stamp=stamp)
    loaded = load_codebooks(path, stamp=stamp)
    assert len(loaded) == 2
    np.testing.assert_array_equal(loaded[1][0].histograms, folds[1][0].histograms)
    np.testing.assert_array_equal(loaded[0][1].weights, folds[0][1].weights)
    other = fingerprint({"components": 10, "seed": 1})
    with pytest.raises(ValueError, match="trained with another configuration"):
        load_codebooks(path, stamp=other)
    with pytest.raises(ValueError, match="codebook file missing"):
        load_codebooks(tmp_path / "none.npz", stamp=stamp)

"""The fast morphological snakes equal skimage's, level set for level set, on a textured frame."""

import numpy as np
import pytest
from skimage.segmentation import (
    inverse_gaussian_gradient,
    morphological_chan_vese,
    morphological_geodesic_active_contour,
)

from rsn.segmentation.morphological_snakes import chan_vese_evolution, geodesic_evolution


@pytest.fixture
def textured():
    """A noisy bright ellipse and a square on a dark ramp, and an off-centre initial disc that
    touches the image border (the operators' border handling matters there)."""
    rng = np.random.default_rng(4)
    rows, cols = np.mgrid[:90, :120]
    image = 0.2 + 0.002 * cols + rng.normal(0, 0.05, (90, 120))
    image[((rows - 45) / 25) ** 2 + ((cols - 50) / 35) ** 2 < 1] += 0.5
    image[5:30, 90:118] += 0.4
    initial = ((rows - 40) ** 2 + (cols - 45) ** 2 < 100) | ((rows < 6) & (cols > 95))
    return image, initial.astype(np.int8)


def _trace(run) -> list[np.ndarray]:
    levels: list[np.ndarray] = []
    run(lambda level_set: levels.append(level_set.copy()))
    return levels


@pytest.mark.parametrize("balloon", [1.0, -1.0, 0.0])
@pytest.mark.parametrize("smoothing", [1, 2])
def test_geodesic_evolution_equals_skimage(textured, balloon, smoothing):
    image, initial = textured
    edges = inverse_gaussian_gradient(image, alpha=100.0, sigma=2.0)
    expected = _trace(
        lambda record: morphological_geodesic_active_contour(
            edges,
            30,
            initial.copy(),
            smoothing=smoothing,
            threshold="auto",
            balloon=balloon,
            iter_callback=record,
        )
    )
    got = _trace(
        lambda record: geodesic_evolution(
            edges,
            initial.copy(),
            iterations=30,
            smoothing=smoothing,
            balloon=balloon,
            callback=record,
        )
    )
    assert len(got) == len(expected) == 31
    assert not (got[-1] == got[0]).all()  # the contour moved
    for ours, theirs in zip(got, expected, strict=True):
        assert ours.dtype == np.int8
        np.testing.assert_array_equal(ours, theirs)


@pytest.mark.parametrize("smoothing", [1, 2])
def test_chan_vese_evolution_equals_skimage(textured, smoothing):
    image, initial = textured
    expected = _trace(
        lambda record: morphological_chan_vese(
            image,
            20,
            init_level_set=initial.copy(),
            smoothing=smoothing,
            lambda1=1.0,
            lambda2=2.0,
            iter_callback=record,
        )
    )
    got = _trace(
        lambda record: chan_vese_evolution(
            image,
            initial.copy(),
            iterations=20,
            smoothing=smoothing,
            lambda1=1.0,
            lambda2=2.0,
            callback=record,
        )
    )
    assert len(got) == len(expected) == 21
    assert not (got[-1] == got[0]).all()
    for ours, theirs in zip(got, expected, strict=True):
        np.testing.assert_array_equal(ours, theirs)

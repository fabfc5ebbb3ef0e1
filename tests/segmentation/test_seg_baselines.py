"""grabCut and snake baselines on a frame with one known blob, and the pile markers."""

import numpy as np

from rsn.segmentation.baselines import grabcut_sweep, pile_seeds, snake_sweep
from rsn.segmentation.mayo import mask_iou


def test_seed_of_a_c_shaped_pile_lies_on_the_pile():
    pile = np.zeros((60, 60), np.uint8)
    pile[10:50, 10:20] = 1  # C shape: its centroid falls in the empty middle
    pile[10:20, 10:50] = 1
    pile[40:50, 10:50] = 1
    pile[5:8, 55:58] = 2
    seeds = pile_seeds(pile)
    assert len(seeds) == 2
    assert pile[tuple(seeds[0])] == 1 and pile[tuple(seeds[1])] == 2
    assert pile_seeds(np.zeros((5, 5), np.uint8)).shape == (0, 2)


def test_grabcut_recovers_a_uniform_blob(blob_frame):
    color, truth, mayo = blob_frame
    seeds = pile_seeds(truth.astype(np.uint8))
    masks = grabcut_sweep(color, seeds, mayo, radii=[10, 20], iterations=3, scale=1.0, seed=1)
    assert len(masks) == 2 and masks[0].shape == truth.shape
    assert all(mask_iou(mask, truth) > 0.9 for mask in masks)
    half = grabcut_sweep(color, seeds, mayo, radii=[20], iterations=3, scale=0.5, seed=1)[0]
    assert mask_iou(half, truth) > 0.85


def test_grabcut_does_not_depend_on_what_ran_before(blob_frame):
    color, truth, mayo = blob_frame
    color = color.copy()
    color[truth] = np.random.default_rng(3).integers(90, 200, (truth.sum(), 3))
    seeds = pile_seeds(truth.astype(np.uint8))
    options = {"radii": [6], "iterations": 2, "scale": 1.0, "seed": 7}
    first = grabcut_sweep(color, seeds, mayo, **options)[0]
    grabcut_sweep(color, seeds, mayo, **{**options, "seed": 8})  # moves OpenCV's generator on
    assert np.array_equal(first, grabcut_sweep(color, seeds, mayo, **options)[0])


def test_snake_grows_from_the_marker_and_stops_at_the_edge(blob_frame):
    color, truth, mayo = blob_frame
    seeds = pile_seeds(truth.astype(np.uint8))
    options = {
        "seed_radius": 4,
        "smoothing": 1,
        "balloon": 1,
        "alpha": 100.0,
        "sigma": 1.0,
        "scale": 1.0,
    }
    masks = snake_sweep(color, seeds, mayo, checkpoints=[0, 5, 60], **options)
    areas = [mask.sum() for mask in masks]
    assert areas[0] < areas[1] < areas[2]
    assert (masks[0] <= truth).all() and mask_iou(masks[2], truth) > 0.85
    assert not (masks[2] & (mayo == 0)).any()

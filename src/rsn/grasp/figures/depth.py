"""The depth model's figure: the dataset's Kinect beside the rig's two cameras."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rsn.augment.segmentation_set import read_original
from rsn.figures import new_figure, save_figure
from rsn.grasp.perception.depth_model import depth_image
from rsn.grasp.perception.depth_statistics import real_height_levels
from rsn.seeding import rng


def depth_figure(raw: Path, fields: list, kinect: dict, ideal: dict, seed: int, path) -> Path:
    """Real colour and depth of two dataset originals beside a synthetic isolated instrument
    and pile under the ``kinect`` and the ``ideal`` camera; depth contrast-stretched alike
    (the 2nd-98th percentile of each crop), larger = nearer.

    `fields` are :class:`rsn.grasp.grasp_depth_model.Field`; the first isolated and the
    first pile are drawn.
    """
    figure, axes = new_figure(2, 4, figsize=(13, 5.6))
    for row, original in enumerate((1, 30)):
        scene = read_original(raw, original)
        axes[row, 0].imshow(scene["color"][..., ::-1])
        axes[row, 0].set_title(f"dataset original {original}: colour", fontsize=9)
        axes[row, 1].imshow(
            _stretch(real_height_levels(scene["depth"]), scene["mayo"] > 0), cmap="gray"
        )
        axes[row, 1].set_title("its Kinect depth (stretched)", fontsize=9)
    picks = [next(f for f in fields if f.piles[0][1]), next(f for f in fields if not f.piles[0][1])]
    for row, field in enumerate(picks):
        for column, (name, camera) in enumerate((("kinect", kinect), ("ideal", ideal)), 2):
            image = depth_image(
                field.height, field.label, camera, rng(seed, "grasp", "figure", row)
            )
            axes[row, column].imshow(_stretch(image, np.ones(image.shape, bool)), cmap="gray")
            kind = "isolated instrument" if field.piles[0][1] else "pile"
            axes[row, column].set_title(f"rig, {kind}: {name} camera", fontsize=9)
    for axis in axes.ravel():
        axis.set_axis_off()
    return save_figure(figure, path)


def _stretch(image: np.ndarray, region: np.ndarray) -> np.ndarray:
    values = image[region & (image > 0)].astype(float)
    low, high = np.percentile(values, [2, 98]) if values.size else (0.0, 255.0)
    return np.clip((image.astype(float) - low) / max(high - low, 1.0), 0, 1)

"""One frame of the segmentation set, read from the image store and checked."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rsn.imagestore import ImageStore

FIELDS = ("color", "depth", "label", "pile", "mayo", "valid")


@dataclass(frozen=True)
class Frame:
    """The fields of one sample (see the augment stage's data contract).

    Attributes
    ----------
    color : (H, W, 3) uint8, BGR
    depth : (H, W) uint8
    label : (H, W) uint8, class ids, 0 = background
    pile : (H, W) uint8, 0 = no pile, k = k-th annotated pile
    mayo : (H, W) uint8, the authors' mayo mask (0/255): the evaluation region
    valid : (H, W) uint8, 1 where the pixel comes from the (rotated) original
    """

    color: np.ndarray
    depth: np.ndarray
    label: np.ndarray
    pile: np.ndarray
    mayo: np.ndarray
    valid: np.ndarray

    @property
    def truth(self) -> np.ndarray:
        """Ground-truth foreground, ``(H, W) bool``: any instrument class."""
        return self.label > 0

    @property
    def region(self) -> np.ndarray:
        """Evaluation region, ``(H, W) bool``: inside the authors' mayo mask and the original."""
        return (self.mayo > 0) & (self.valid > 0)


def check_color_depth(color: np.ndarray, depth: np.ndarray | None, name: str) -> None:
    """Raise ``ValueError`` naming `name` unless `color` is (H, W, 3) and `depth` (H, W) uint8."""
    if color.ndim != 3 or color.shape[2] != 3 or color.dtype != np.uint8:
        raise ValueError(f"{name}: colour must be (H, W, 3) uint8, got {color.shape} {color.dtype}")
    if depth is None:
        raise ValueError(f"{name}: the depth image is missing")
    if depth.shape != color.shape[:2] or depth.dtype != np.uint8:
        raise ValueError(
            f"{name}: depth is {depth.shape} {depth.dtype}, the colour image is "
            f"{color.shape[:2]}: both must be (H, W) uint8 of the same size"
        )


def load_frame(store: ImageStore, sample: int) -> Frame:
    """Sample `sample` of `store` as a :class:`Frame`; ``ValueError`` for a missing or odd field."""
    missing = [field for field in FIELDS if field not in store.fields]
    name = f"{store.path} sample {sample}"
    if "depth" in missing:
        raise ValueError(
            f"{name}: the depth image is missing (store fields {sorted(store.fields)})"
        )
    if missing:
        raise ValueError(f"{name}: fields {missing} missing (store has {sorted(store.fields)})")
    frame = Frame(**{field: store.get(sample, field) for field in FIELDS})
    check_color_depth(frame.color, frame.depth, name)
    return frame

"""The whole mayo tray of Figure 12 as one scene, and the next pile to pick from it.

Layout. A tray is the scene layout of :func:`rsn.grasp.sim.piles.make_layout` (all 31 instruments
of :func:`rsn.grasp.sim.instruments.mayo_set`, retractor 2, scalpel 5, Babcock 6, scissors 8,
hemostat 10, in six overlapping flat piles and standing groups leaning on the back wall),
drawn from its own stream ``rng(seed, "grasp", "tray", tray)`` (the type in front of the
layout's "target" pile is drawn from the same stream; the tray study has no target). Layouts
whose piles interpenetrate at spawn are redrawn; the rest settles for ``settle_s`` with every
instrument dynamic (:func:`settled_tray`), and what settles is the tray every protocol starts
from.

What the robot sees. Nothing is segmented: the rig's camera labels every pixel with the
instrument it sees (:func:`rsn.grasp.perception.camera.heightmap`), and a pile's mask is the pixels
of the instruments still on the tray that the layout put in that pile (the pile masks of what is
left, :func:`pile_masks`). A pile that has come apart (its middle picked) is as many piles as its
mask has connected parts (:func:`split_piles`; id ``pile * PART + part``): the pose estimate's scan
line through the centroid of two parts would meet neither.

The next pile (:func:`next_pile`): among the piles with at least ``min_pixels`` visible
pixels, the one with the fewest failed attempts in a row (so the robot moves on from a pile
it keeps missing), then the highest (the top of its heap: the most exposed instrument, lying
on the others, and the one whose removal uncovers the most), then the lowest pile id.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np
import pybullet as pb

from rsn.grasp.sim.instruments import TYPES
from rsn.grasp.sim.piles import (
    TRAY_HALF,
    Layout,
    build_world,
    make_layout,
    piles_overlap,
    settled_poses,
)
from rsn.seeding import rng

LAYOUT_DRAWS = 20
OFF_TRAY_DROP = 0.005  # m below the tray's top: fallen off it
PART = 100  # a split pile's id: pile * PART + part


@dataclass(frozen=True)
class Tray:
    """A settled tray: its layout and every instrument's settled ``(position, orientation)``."""

    index: int
    layout: Layout
    poses: list[tuple[tuple, tuple]]


def settled_tray(
    client: int, index: int, seed: int, *, standing_fraction: float, settle_steps: int
) -> Tray:
    """Draw tray `index` (module doc), settle it in `client` and return it.

    Raises
    ------
    ValueError
        When no collision-free layout comes in ``LAYOUT_DRAWS`` draws.
    """
    stream = rng(seed, "grasp", "tray", index)
    front = TYPES[int(stream.integers(len(TYPES)))]
    for _ in range(LAYOUT_DRAWS):
        layout = make_layout(front, stream, standing_fraction=standing_fraction)
        bodies, _ = build_world(client, layout)
        if not piles_overlap(client, bodies, layout):
            for _ in range(settle_steps):
                pb.stepSimulation(physicsClientId=client)
            return Tray(index, layout, settled_poses(client, bodies))
        for body in bodies:
            pb.removeBody(body, physicsClientId=client)
    raise ValueError(f"tray {index}: no collision-free layout in {LAYOUT_DRAWS} draws")


def on_tray(position) -> bool:
    """Whether a body's centre ``(3,)`` (m) lies over the tray and not below its top."""
    x, y, z = position
    return abs(x) <= TRAY_HALF[0] and abs(y) <= TRAY_HALF[1] and z > -OFF_TRAY_DROP


def pile_masks(label: np.ndarray, piles: dict[int, list[int]]) -> dict[int, np.ndarray]:
    """Each pile's mask ``(H, W) bool`` in a camera label image ``(H, W) int``.

    Parameters
    ----------
    label : (H, W) int
        Index of the instrument each pixel sees, -1 none
        (:func:`rsn.grasp.perception.camera.heightmap`).
    piles : dict of int to list of int
        Pile id to the instrument indices (into the label's numbering) still on the tray.
    """
    return {pile: np.isin(label, members) for pile, members in piles.items()}


def split_piles(label: np.ndarray, piles: dict[int, list[int]]) -> dict[int, list[int]]:
    """The piles of `piles` (id to instrument indices) split into their mask's connected parts
    (8-connected in the label image ``(H, W) int``), ids ``pile * PART + part``; the members of
    a part are the instruments seen in it."""
    parts: dict[int, list[int]] = {}
    for pile, members in piles.items():
        count, components = cv2.connectedComponents(
            np.isin(label, members).astype(np.uint8), connectivity=8
        )
        for part in range(1, min(count, PART)):
            seen = np.unique(label[components == part])
            parts[pile * PART + part - 1] = [int(k) for k in seen if k in members]
    return parts


def next_pile(
    height: np.ndarray,
    masks: dict[int, np.ndarray],
    failures: dict[int, int],
    *,
    min_pixels: int,
) -> int | None:
    """The pile to pick next (module doc), or None when no pile shows `min_pixels` pixels.

    Parameters
    ----------
    height : (H, W) float
        Heights above the tray (m) of the camera's view.
    masks : dict of int to (H, W) bool
        The piles' masks (:func:`pile_masks`).
    failures : dict of int to int
        Failed attempts in a row per pile (absent: none).
    min_pixels : int, keyword-only
    """
    candidates = []
    for pile, mask in masks.items():
        if mask.shape != height.shape:
            raise ValueError(f"pile {pile}: mask {mask.shape} and height {height.shape} differ")
        if int(mask.sum()) >= min_pixels:
            candidates.append((failures.get(pile, 0), -float(height[mask].max()), pile))
    return min(candidates)[2] if candidates else None

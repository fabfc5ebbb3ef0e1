"""Duplicate originals of the recognition set, merged into one cross-validation group.

The camera and the cloth never moved within a class, so the background is the same in all
originals of a class and only the instrument differs. An original's instrument mask is the set
of pixels far (> ``foreground_threshold`` grey levels in some channel) from the per-pixel median
of the class's 20 originals (even when fewer are used), opened by 3 x 3.

Two originals of a class are duplicates when their masks overlap with IoU >= ``iou`` after the
best rigid alignment within the search: the second mask mirrored (if ``mirror``) and turned
about its own centroid by each angle of ``-max_angle..max_angle`` in steps of ``angle_step``
degrees, then translated by at most ``max_shift`` px on each axis. The translations are searched
exhaustively as one cross-correlation per turn (:func:`cv2.matchTemplate`, on the masks' bounding
boxes), so the best shift is exact on the pixel grid; turned masks are bilinear, thresholded at
one half, and their intersections with the first mask are integer pixel counts. Across classes
(different sizes and crops) two originals are duplicates when their grey 64 x 48 thumbnails
correlate >= ``cross_class``.

Why these defaults: the published set has two byte-identical pairs (scalpel
13 = 14, Babcock 12 = 13) and one pair moved by ~11 px (scissors 2 and 13, IoU 0.91), which a
12 px translation-only search at IoU 0.85 finds; it misses pairs of one pose moved by 16-20 px or
turned by a few degrees (scalpel 7/9: IoU 0.90 at 3 degrees and (19, -12) px; Babcock 7/10: 0.79;
scissors 1/15: 0.77 at 16 px). An instrument put back on the pad by hand drifts by a few
degrees and a few tens of pixels, and the augmentation mirrors every original, so a mirrored
pose is the same sample too (scalpel 9/17: 0.80 mirrored). Turns of 45 degrees and more (what
the augmentation adds) are not searched: that far, a pose is another layout of the pad (how
much the recognition features see through turns is the robustness study's caveat). Below 1, the
best-aligned IoUs of the originals form a continuum with no gap (0.82, 0.80, 0.79, 0.77, 0.76,
0.75, 0.73, 0.73, 0.67, ...; thin masks lose IoU fast to a pixel of misalignment), so the
threshold is a convention: the config's 0.75 merges the pairs named above, all of which look
like one pose, and the stage lists every merged pair.
Duplicates share one ``group`` (the smallest ``cls * 20 + original`` among them).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import cv2
import numpy as np
import pandas as pd

from rsn.augment.alignment import Mask, best_turn
from rsn.augment.variants import ORIGINALS_PER_CLASS

_THUMBNAIL = (64, 48)
# A pair whose best IoU at half resolution (every other angle) is this far below the rule's is
# not searched at full resolution. On the published originals the coarse score is at most 0.12
# below the full one (Babcock 13/17: 0.70 for 0.82); the bench checks that the full search of
# every pair merges the same pairs.
_COARSE_MARGIN = 0.25
COLUMNS = [
    "cls_a",
    "original_a",
    "cls_b",
    "original_b",
    "identical",
    "iou",
    "shift_x",
    "shift_y",
    "angle",
    "mirror",
    "correlation",
]


@dataclass(frozen=True)
class DuplicateRule:
    """When two originals are one picture (``cfg.augment.recognition.duplicates``).

    Attributes
    ----------
    foreground_threshold : float
        Grey levels from the class's background above which a pixel is instrument.
    iou : float
        Minimum instrument-mask IoU, after the best alignment, of a duplicate pair in one class.
    max_shift : int
        Largest translation (pixels, each axis) tried when aligning two masks.
    max_angle : float
        Largest turn (degrees, either way) of the second mask about its centroid; 0: none.
    angle_step : float
        Step (degrees) of the turns tried between ``-max_angle`` and ``max_angle``.
    mirror : bool
        Also try the second mask mirrored (flipped left-right about its centroid).
    cross_class : float
        Minimum grey-thumbnail correlation of a duplicate pair from two classes.
    """

    foreground_threshold: float
    iou: float
    max_shift: int
    max_angle: float
    angle_step: float
    mirror: bool
    cross_class: float

    @classmethod
    def from_config(cls, cfg: Mapping[str, Any]) -> DuplicateRule:
        """Build from the ``augment.recognition.duplicates`` node (any mapping of these keys).

        Raises
        ------
        ValueError
            For a negative shift or angle, or a step that is not positive while turns are on.
        """
        rule = cls(
            foreground_threshold=float(cfg["foreground_threshold"]),
            iou=float(cfg["iou"]),
            max_shift=int(cfg["max_shift"]),
            max_angle=float(cfg["max_angle"]),
            angle_step=float(cfg["angle_step"]),
            mirror=bool(cfg["mirror"]),
            cross_class=float(cfg["cross_class"]),
        )
        if rule.max_shift < 0 or rule.max_angle < 0:
            raise ValueError(
                "augment.recognition.duplicates: max_shift and max_angle must be >= 0, "
                f"got {rule.max_shift} and {rule.max_angle}"
            )
        if rule.max_angle > 0 and rule.angle_step <= 0:
            raise ValueError(
                f"augment.recognition.duplicates.angle_step: {rule.angle_step} must be > 0"
            )
        return rule

    @property
    def turns(self) -> list[tuple[bool, float]]:
        """Every (mirror, angle) tried, the identity first (it wins ties), then by size."""
        steps = int(np.floor(self.max_angle / self.angle_step + 1e-9)) if self.max_angle else 0
        angles = [0.0]
        for k in range(1, steps + 1):
            angles += [k * self.angle_step, -k * self.angle_step]
        mirrors = (False, True) if self.mirror else (False,)
        return [(mirror, angle) for mirror in mirrors for angle in angles]


def class_background(originals: Sequence[np.ndarray]) -> np.ndarray:
    """Per-pixel median of a class's originals, ``(H, W, 3)`` float: the cloth without the
    instrument, since the camera and the cloth never moved within a class."""
    return np.median(np.stack(originals), axis=0)


def _foreground(image: np.ndarray, background: np.ndarray, threshold: float) -> np.ndarray:
    far = np.abs(image.astype(np.int16) - background).max(axis=2) > threshold
    opened = cv2.morphologyEx(far.astype(np.uint8), cv2.MORPH_OPEN, np.ones((3, 3), np.uint8))
    return opened.astype(np.float32)


def _thumbnail(image: np.ndarray) -> np.ndarray:
    grey = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY)
    small = cv2.resize(grey, _THUMBNAIL, interpolation=cv2.INTER_AREA).astype(np.float64)
    small -= small.mean()
    return small / max(float(np.linalg.norm(small)), 1e-9)


def _pair(
    first: tuple[int, int], second: tuple[int, int], identical: bool, **measured: Any
) -> dict[str, Any]:
    return {
        "cls_a": first[0],
        "original_a": first[1],
        "cls_b": second[0],
        "original_b": second[1],
        "identical": identical,
        **measured,
    }


Pair = tuple[tuple[int, int], tuple[int, int]]


def _best_alignments(
    pairs: Sequence[Pair],
    masks: Mapping[tuple[int, int], Mask],
    rule: DuplicateRule,
    *,
    max_shift: int,
    pool: ThreadPoolExecutor,
) -> dict[Pair, tuple[float, int, int, float, bool]]:
    """The best ``(iou, shift_x, shift_y, angle, mirror)`` of each pair's first mask and the
    turns of `rule` of its second (:func:`rsn.augment.alignment.best_turn`)."""
    seconds = sorted({second for _, second in pairs})
    tried = rule.turns

    def every_turn(key: tuple[int, int]) -> list[Mask]:
        return [masks[key].turned(mirror, angle) for mirror, angle in tried]

    def align(pair: Pair) -> tuple[float, int, int, float, bool]:
        best, (iou, dx, dy) = best_turn(masks[pair[0]], turns[pair[1]], max_shift)
        mirror, angle = tried[best]
        return iou, dx, dy, angle, mirror

    turns = dict(zip(seconds, pool.map(every_turn, seconds), strict=True))
    return dict(zip(pairs, pool.map(align, pairs), strict=True))


def _within_class(
    members: Sequence[tuple[int, int]],
    originals: Mapping[tuple[int, int], np.ndarray],
    background: np.ndarray,
    rule: DuplicateRule,
    pool: ThreadPoolExecutor,
    *,
    coarse: bool,
) -> list[dict[str, Any]]:
    """Every pair of `members` (one class) at its best alignment, ``identical`` measured.

    With `coarse`, every pair is first scored at half resolution (masks halved, then turned by
    every other angle of the rule); only a pair that comes within :data:`_COARSE_MARGIN` of the
    rule's IoU is searched at full resolution, the others keep their coarse score (shift
    doubled).
    """

    def mask_of(key: tuple[int, int]) -> Mask:
        return Mask.of(_foreground(originals[key], background, rule.foreground_threshold))

    masks = dict(zip(members, pool.map(mask_of, members), strict=True))
    pairs = [(first, second) for i, first in enumerate(members) for second in members[i + 1 :]]
    scores = {}
    if coarse:
        halves = {key: mask.halved() for key, mask in masks.items()}
        # Every other angle: a turn half a step off still scores within the margin.
        sparse = replace(rule, angle_step=2 * rule.angle_step)
        reach = (rule.max_shift + 1) // 2 + 1
        halved = _best_alignments(pairs, halves, sparse, max_shift=reach, pool=pool)
        scores = {
            pair: (iou, 2 * dx, 2 * dy, *turn) for pair, (iou, dx, dy, *turn) in halved.items()
        }
        pairs = [pair for pair in pairs if scores[pair][0] >= rule.iou - _COARSE_MARGIN]
    scores |= _best_alignments(pairs, masks, rule, max_shift=rule.max_shift, pool=pool)
    rows = []
    for (first, second), (iou, dx, dy, angle, mirror) in sorted(scores.items()):
        identical = bool(np.array_equal(originals[first], originals[second]))
        measured = {"iou": iou, "shift_x": dx, "shift_y": dy, "angle": angle, "mirror": mirror}
        rows.append(_pair(first, second, identical, **measured))
    return rows


def find_duplicates(
    originals: Mapping[tuple[int, int], np.ndarray],
    rule: DuplicateRule,
    *,
    backgrounds: Mapping[int, np.ndarray] | None = None,
    jobs: int = 1,
    coarse: bool = True,
) -> pd.DataFrame:
    """Pairs of originals that are the same picture (or nearly), within and across classes.

    Parameters
    ----------
    originals : mapping of (cls, original) to (H, W, 3) uint8
        All originals of one class share one size.
    rule : DuplicateRule
    backgrounds : mapping of cls to (H, W, 3), keyword-only, optional
        The instrument-free image of each class. Default: the per-pixel median of the class's
        `originals`, which needs at least 3 of them (the median of two is their mean, which
        holds both instruments).
    jobs : int, keyword-only
        Threads for the alignments (OpenCV releases the GIL); the result does not depend on it.
    coarse : bool, keyword-only
        Score every pair at half resolution first and search at full resolution only those
        that come close to ``rule.iou`` (the default, ~5x faster); False searches every pair at
        full resolution (the bench's reference).

    Returns
    -------
    pandas.DataFrame
        One row per pair with ``cls_a, original_a, cls_b, original_b, identical`` (same decoded
        pixels), ``iou, shift_x, shift_y, angle, mirror`` (within a class, the best alignment:
        ``b`` mirrored if ``mirror``, turned by ``angle`` degrees about its centroid, covers
        ``a`` moved by the shift) and ``correlation`` (across classes); and the attribute
        ``attrs["closest"]``: the highest non-duplicate IoU and correlation.
    """
    keys = sorted(originals)
    rows = []
    closest = {"iou": 0.0, "correlation": -1.0}
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        for cls in sorted({key[0] for key in keys}):
            members = [key for key in keys if key[0] == cls]
            shapes = {originals[key].shape for key in members}
            if len(shapes) != 1:
                raise ValueError(f"class {cls}: originals differ in size {sorted(shapes)}")
            if backgrounds is not None:
                background = backgrounds[cls]
            elif len(members) >= 3:
                background = class_background([originals[key] for key in members])
            else:
                raise ValueError(f"class {cls}: {len(members)} originals, too few for a background")
            for row in _within_class(members, originals, background, rule, pool, coarse=coarse):
                if row["identical"] or row["iou"] >= rule.iou:
                    rows.append(row | {"correlation": float("nan")})
                else:
                    closest["iou"] = max(closest["iou"], row["iou"])
    thumbnails = {key: _thumbnail(originals[key]) for key in keys}
    for i, first in enumerate(keys):
        for second in keys[i + 1 :]:
            if first[0] == second[0]:
                continue
            correlation = float((thumbnails[first] * thumbnails[second]).sum())
            if correlation >= rule.cross_class:
                same_size = originals[first].shape == originals[second].shape
                identical = same_size and np.array_equal(originals[first], originals[second])
                rows.append(
                    _pair(
                        first,
                        second,
                        identical,
                        iou=float("nan"),
                        shift_x=0,
                        shift_y=0,
                        angle=0.0,
                        mirror=False,
                        correlation=correlation,
                    )
                )
            else:
                closest["correlation"] = max(closest["correlation"], correlation)
    table = pd.DataFrame(rows, columns=COLUMNS)
    table.attrs["closest"] = closest
    return table


def group_ids(
    keys: Sequence[tuple[int, int]], duplicates: pd.DataFrame
) -> dict[tuple[int, int], int]:
    """Cross-validation group of each (cls, original): duplicates merged (union-find).

    A group is named by the smallest ``cls * 20 + original`` of its members, so a class's
    originals without duplicates keep their own global id.
    """
    parent = {key: key for key in keys}

    def root(key: tuple[int, int]) -> tuple[int, int]:
        while parent[key] != key:
            key = parent[key]
        return key

    for row in duplicates.itertuples():
        first, second = root((row.cls_a, row.original_a)), root((row.cls_b, row.original_b))
        parent[max(first, second)] = min(first, second)
    return {key: root(key)[0] * ORIGINALS_PER_CLASS + root(key)[1] for key in keys}

"""Contact sheets for labelling the dataset's real piles flat or standing by eye.

The dataset has no pose truth, so ``labels/real_pile_poses.csv`` was made by hand from these
sheets (``labels/README.md``): for a seeded sample of the unrotated frames' ground-truth piles,
each cell shows the pile's colour crop with its LabelMe outline beside its depth crop
contrast-stretched over the crop (2nd to 98th percentile of the valid pixels). The pose call
(``sigma_h``) is not shown, so the label does not see what it judges.

Run ``python -m rsn.grasp.figures.pile_sheets --store data/augmented/segmentation --out sheets/``.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np

from rsn.imagestore import ImageStore

CELL = 160  # px, each of the colour and depth halves of a cell
MARGIN = 12  # px of tray kept around a pile's bounding box


def pile_sheets(
    store: ImageStore, out: Path, *, sample: int, seed: int, columns: int = 3, rows: int = 4
) -> list[tuple[int, int]]:
    """Write sheets of `sample` randomly chosen piles; return their ``(original, pile)`` ids.

    Parameters
    ----------
    store : ImageStore
        The segmentation store (fields ``color`` (H, W, 3) uint8 BGR, ``depth``, ``pile``).
    out : Path
        Folder for ``sheet_NN.png``.
    sample, seed : int
        How many piles, drawn without replacement by ``numpy.random.default_rng(seed)``.
    """
    frames = store.index[store.index["angle"] == 0]
    piles = []
    for row, original in zip(frames["sample"], frames["original"], strict=True):
        labels = store.get(int(row), "pile")
        piles += [(int(original), int(k), int(row)) for k in np.unique(labels[labels > 0])]
    if sample > len(piles):
        raise ValueError(f"sample={sample}: the store has only {len(piles)} piles")
    chosen = sorted(
        piles[i] for i in np.random.default_rng(seed).choice(len(piles), sample, replace=False)
    )
    out.mkdir(parents=True, exist_ok=True)
    per_sheet = columns * rows
    for start in range(0, sample, per_sheet):
        cells = [_cell(store, *pile) for pile in chosen[start : start + per_sheet]]
        cells += [np.zeros_like(cells[0])] * (per_sheet - len(cells))
        grid = np.vstack([np.hstack(cells[r * columns : (r + 1) * columns]) for r in range(rows)])
        cv2.imwrite(str(out / f"sheet_{start // per_sheet:02d}.png"), grid)
    return [(original, pile) for original, pile, _ in chosen]


def _cell(store: ImageStore, original: int, pile: int, row: int) -> np.ndarray:
    mask = store.get(row, "pile") == pile
    ys, xs = np.nonzero(mask)
    top, bottom = max(ys.min() - MARGIN, 0), ys.max() + MARGIN + 1
    left, right = max(xs.min() - MARGIN, 0), xs.max() + MARGIN + 1
    color = np.ascontiguousarray(store.get(row, "color")[top:bottom, left:right])
    outline, _ = cv2.findContours(
        mask[top:bottom, left:right].astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE
    )
    cv2.drawContours(color, outline, -1, (0, 255, 255), 1)
    depth = store.get(row, "depth")[top:bottom, left:right].astype(float)
    valid = depth[depth > 0]
    low, high = np.percentile(valid, [2, 98]) if valid.size else (0.0, 1.0)
    stretched = np.clip((depth - low) / max(high - low, 1.0) * 255, 0, 255).astype(np.uint8)
    halves = [_fit(color), _fit(cv2.applyColorMap(stretched, cv2.COLORMAP_VIRIDIS))]
    cell = np.hstack(halves)
    cv2.putText(
        cell,
        f"o{original} p{pile}",
        (4, 14),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.45,
        (255, 255, 255),
        1,
        cv2.LINE_AA,
    )
    return cv2.copyMakeBorder(cell, 2, 2, 2, 2, cv2.BORDER_CONSTANT, value=(90, 90, 90))


def _fit(image: np.ndarray) -> np.ndarray:
    scale = CELL / max(image.shape[:2])
    resized = cv2.resize(image, None, fx=scale, fy=scale, interpolation=cv2.INTER_NEAREST)
    canvas = np.zeros((CELL, CELL, 3), np.uint8)
    canvas[: resized.shape[0], : resized.shape[1]] = resized
    return canvas


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--store", type=Path, required=True)
    parser.add_argument("--out", type=Path, required=True)
    parser.add_argument("--sample", type=int, default=60)
    parser.add_argument("--seed", type=int, default=20)
    args = parser.parse_args()
    for original, pile in pile_sheets(
        ImageStore(args.store), args.out, sample=args.sample, seed=args.seed
    ):
        print(f"{original},{pile}")


if __name__ == "__main__":
    main()

"""Cost of regenerating one original's 32 variants, against decoding the authors' 32 JPEGs.

Baseline (same run): ``cv2.imread`` of the 32 published files of the original. Measured: our
rotation + mirror + PCA lighting of variant 0 into 32 images, and the duplicate search over
all 100 originals with the stage's rule (params.yaml): the default coarse-to-fine search on one
and on two threads, and the full-resolution search of every pair (the reference the coarse pass
must agree with). Uses ``data/raw`` (run ``dvc repro download`` first) or ``$RSN_RAW``.
"""

from __future__ import annotations

import os
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from omegaconf import OmegaConf

from rsn.augment.duplicates import DuplicateRule, class_background, find_duplicates
from rsn.augment.pca_lighting import apply_pca_lighting, fit_pca_lighting
from rsn.augment.variants import CLASSES, PUBLISHED_ANGLES, published_path, transform, variant_of
from rsn.images import read_image

ROOT = Path(__file__).resolve().parents[1]
RAW = Path(os.environ.get("RSN_RAW", ROOT / "data/raw"))
REPEATS = 5


def _best_of(function, repeats: int = REPEATS) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    originals = {
        (cls, o): read_image(published_path(RAW, cls, 32 * o), color=True)
        for cls in range(CLASSES)
        for o in range(20)
    }
    lighting = fit_pca_lighting(originals.values())
    source = originals[0, 0]
    recipe = [variant_of(v, angles=PUBLISHED_ANGLES, mirror=True) for v in range(32)]
    alpha = np.array([0.05, -0.1, 0.1])

    def decode() -> None:
        for y in range(32):
            read_image(published_path(RAW, 0, y), color=True)

    def regenerate() -> None:
        for variant in recipe:
            image = transform(source, variant.angle, variant.mirror)
            if variant.pca:
                apply_pca_lighting(image, lighting, alpha)

    backgrounds = {
        cls: class_background([originals[cls, o] for o in range(20)]) for cls in range(CLASSES)
    }

    # The stage's own rule, so the bench times the search the pipeline runs.
    rule = DuplicateRule.from_config(
        OmegaConf.load(ROOT / "params.yaml").augment.recognition.duplicates
    )
    # The earlier rule: translation only, 12 px.
    narrow = replace(rule, iou=0.85, max_shift=12, max_angle=0.0, mirror=False)
    found = {}

    def duplicates(jobs: int, coarse: bool = True, search_rule: DuplicateRule = rule):
        def search() -> None:
            table = find_duplicates(
                originals, search_rule, backgrounds=backgrounds, jobs=jobs, coarse=coarse
            )
            pairs = {tuple(pair) for pair in table.iloc[:, :4].to_numpy().tolist()}
            found[jobs, coarse, search_rule] = pairs

        return search

    baseline = _best_of(decode)
    ours = _best_of(regenerate)
    print(f"decode 32 published JPEGs (baseline): {baseline * 1e3:.1f} ms")
    print(f"regenerate 32 variants:               {ours * 1e3:.1f} ms = {ours / baseline:.2f} x")
    for label, jobs, coarse, search_rule, repeats in (
        ("translation-only search (before), 1 thread:", 1, True, narrow, 3),
        ("duplicate search, 1 thread:                ", 1, True, rule, 3),
        ("duplicate search, 2 threads:               ", 2, True, rule, 3),
        ("full-resolution search, 2 threads:         ", 2, False, rule, 1),
    ):
        search = _best_of(duplicates(jobs, coarse, search_rule), repeats)
        print(f"{label} {search:.2f} s = {search / baseline:.0f} x")
    agree = found[1, True, rule] == found[2, True, rule] == found[2, False, rule]
    print(f"{len(found[2, False, rule])} pairs merged; coarse and full searches agree: {agree}")
    print(f"load average: {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()

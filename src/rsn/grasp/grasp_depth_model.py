"""DVC stage ``grasp_depth_model``: the dataset's Kinect measured, the rig's camera fitted to it.

1. *Real.* On every ``image_original`` scene of the segmentation dataset, the statistics of
   :mod:`rsn.grasp.perception.depth_statistics` (tray: the mayo mask less the LabelMe piles and what
   stands off the tray's surface; piles: the LabelMe polygons, scalpel and retractor piles
   *isolated*), and the JPEG quality of the files.
2. *Split.* The originals are split in two halves by a seeded permutation
   (``rng(seed, "grasp", "depth-model", "split")``): the parameters are fitted on ``fit``, the
   match is judged on ``test``.
3. *Synthetic.* Comparable rig scenes, cast once by the rig's ray-cast camera at its 1 mm
   pixels: an *isolated* scalpel or retractor lying on the bare tray, and a *pile* (a trial
   scene's target pile of hemostats, scissors or Babcock forceps, flat or standing, settled),
   each masked like a hand-drawn LabelMe polygon (the convex hull of its pixels grown by
   ``hull_grow_px``). Fit and test scenes come from different streams.
4. *Fit* (:func:`fit`), on the fit half's scene means only (no grasp outcome enters it):
   the correlated and white noise on bare-tray images (patch noise, pixel noise,
   autocorrelation; grid, then Nelder-Mead on the same noise draws); then, twice in turn, the
   blur on the depth edge rise and the steel's read height on the isolated instruments'
   standout (the grid's ``steel_gain`` candidates, the bias fitted); the hole rates from the
   invalid share and its edge share (two probes, non-negative least squares); the JPEG
   quality is the files'. Losses are squared differences in units of the real scenes' spread.
5. *Match.* On the test half, per statistic: the real scenes' mean with a percentile-bootstrap
   interval (``bootstrap``) and their 95 % range (2.5th-97.5th percentile over scenes), and
   the synthetic test scenes' mean under the fitted and the ideal camera. A statistic
   *matches* when the synthetic mean lies in the real scenes' 95 % range: the question is
   whether the rig's image could be one of the dataset's, and a mean's interval is the wrong
   yardstick for that (a perfect model, fitted on one half, falls outside the other half's
   interval of the mean in about one statistic of six by sampling alone); whether it also lies
   in the interval of the mean is reported beside it (``in_mean_interval``). Also a
   two-sample KS test of the tray patches' noise (``ks_patches_per_scene`` patches drawn per
   scene on both sides); the model passes when every statistic matches and KS p >
   ``ks_alpha``.

Outputs: ``paths.grasp_depth_model`` (``real``, ``synthetic``, ``match``, ``ks_p``,
``parameters``, ``jpeg_quality``, ``split``) and the figure ``depth_model.png`` (real and
synthetic crops side by side). Its ``parameters`` are the ``kinect`` camera of every stage
that looks under ``grasp.camera.model: kinect``
(:func:`rsn.grasp.perception.depth_model.camera_settings`): what was measured flows on, nothing is
typed in.
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import cv2
import numpy as np
import pybullet as pb
from joblib import Parallel, delayed
from omegaconf import DictConfig, OmegaConf
from scipy import stats as scipy_stats
from scipy.optimize import minimize, nnls
from tqdm import tqdm

from rsn.augment.labelme import CLASSES
from rsn.augment.segmentation_set import ORIGINALS, SEGMENTATION_DIR, read_original
from rsn.grasp.figures.depth import depth_figure
from rsn.grasp.perception import depth_statistics as ds
from rsn.grasp.perception.camera import heightmap
from rsn.grasp.perception.depth_model import KinectParams, depth_image
from rsn.grasp.sim.instruments import SHAPES
from rsn.grasp.sim.piles import Layout, Placement, build_world, make_layout
from rsn.grasp.sim.world import rig_world
from rsn.io import write_json
from rsn.seeding import rng
from rsn.stats import percentile_interval

ISOLATED_CLASSES = ("scalpel", "retractor")
PILE_TYPES = ("hemostat", "scissors", "babcock")
NOISE_STATISTICS = ("patch_noise", "pixel_noise", *(f"autocorrelation_{lag}" for lag in ds.LAGS))
# Steel: the read height of thin isolated instruments. Checked, not fitted: a pack's standout
# (as much the pack's make-up as the camera's) and the spread within an isolated pile's
# polygon (6.4 levels on the dataset, 3 under either rig camera: the drape's folds under the
# polygon, which the rig's flat tray does not have, pulled the bias to the grid's edge).
STEEL_STATISTICS = ("standout_isolated",)
REAL_ONLY = ("edge_rise_colour", "invalid_tray")


@dataclass(frozen=True)
class Field:
    """One synthetic scene as the ray cast sees it: height (m), label, tray and pile masks."""

    height: np.ndarray
    label: np.ndarray
    tray: np.ndarray
    piles: list[tuple[np.ndarray, bool]]


def real_scene(raw: Path, original: int, settings: ds.Settings, regions: dict) -> dict:
    """Statistics and tray patch noise of dataset original `original`."""
    fields = read_original(raw, original)
    height = ds.real_height_levels(fields["depth"])
    piles = []
    for number in range(1, int(fields["pile"].max()) + 1):
        mask = fields["pile"] == number
        if mask.any():
            name = CLASSES[int(np.bincount(fields["label"][mask]).argmax())]
            piles.append((mask, name in ISOLATED_CLASSES))
    tray = ds.real_regions(height, fields["mayo"], piles, **regions)
    statistics, patches = ds.measure(height, tray, piles, settings, colour=fields["color"])
    return {"original": original, "statistics": statistics, "patches": patches}


def synthetic_field(
    kind: str, index: int, grasp: dict, seed: int, split: str, grow: int, margin: int
) -> Field:
    """Cast synthetic scene `index` of `kind` ("isolated" or "pile") of `split` (module doc)."""
    stream = rng(seed, "grasp", "depth-model", split, kind, index)
    with rig_world(grasp["rig"]) as (client, params):
        if kind == "isolated":
            name = ISOLATED_CLASSES[index % len(ISOLATED_CLASSES)]
            yaw = float(stream.uniform(0, np.pi))
            layout = Layout(
                [
                    Placement(
                        name,
                        (0.0, 0.0, SHAPES[name].thickness / 2),
                        tuple(pb.getQuaternionFromEuler([0, 0, yaw])),
                        0,
                    )
                ],
                0,
                0,
                False,
            )
            bodies, _ = build_world(client, layout)
        else:
            layout = make_layout(
                PILE_TYPES[index % len(PILE_TYPES)],
                stream,
                standing_fraction=grasp["standing_fraction"],
            )
            bodies, _ = build_world(client, layout)
            for _ in range(int(round(grasp["settle_s"] / params.time_step))):
                pb.stepSimulation(physicsClientId=client)
        members = [i for i, p in enumerate(layout.placements) if p.pile == layout.target_pile]
        centre = np.mean(
            [
                pb.getBasePositionAndOrientation(bodies[i], physicsClientId=client)[0][:2]
                for i in members
            ],
            axis=0,
        )
        height, label, _ = heightmap(
            client,
            bodies,
            centre=tuple(centre),
            size=tuple(grasp["camera"]["roi"]),
            resolution=grasp["camera"]["resolution"],
        )
    pile = _hull(np.isin(label, members), grow)
    # The bare tray as on the dataset's images: off every instrument and pile by margin_px.
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * margin + 1,) * 2)
    near = cv2.dilate(((label >= 0) | pile).astype(np.uint8), kernel) > 0
    tray = ~near & (height < 0.0005)
    return Field(height, label, tray, [(pile, kind == "isolated")])


def _hull(mask: np.ndarray, grow: int) -> np.ndarray:
    points = cv2.findNonZero(mask.astype(np.uint8))
    out = np.zeros(mask.shape, np.uint8)
    if points is not None:
        cv2.fillPoly(out, [cv2.convexHull(points)], 1)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * grow + 1,) * 2)
    return cv2.dilate(out, kernel) > 0


def synthetic_statistics(
    fields: list[Field], camera: dict, settings: ds.Settings, stream_key, wanted=None
):
    """Per-scene statistics and patch noise of `fields` under `camera` (a ``grasp.camera``)."""
    results = []
    for index, field in enumerate(fields):
        noise = rng(*stream_key, index)
        image = depth_image(field.height, field.label, camera, noise)
        results.append(ds.measure(image, field.tray, field.piles, settings, wanted=wanted))
    return results


def _means(results) -> dict[str, float]:
    table = {name: [r[0][name] for r in results] for name in ds.STATISTICS}
    return {
        name: float(np.nanmean(v)) if np.isfinite(v).any() else float("nan")
        for name, v in table.items()
    }


def _loss(means: dict, target: dict, spread: dict, names) -> float:
    return float(
        sum(
            ((means[n] - target[n]) / spread[n]) ** 2
            for n in names
            if np.isfinite(means[n]) and np.isfinite(target[n])
        )
    )


def fit(
    fields: list[Field],
    camera: dict,
    settings: ds.Settings,
    target: dict,
    spread: dict,
    grid: dict,
    seed: int,
    jpeg_quality: int,
    edge_px: int,
    jobs: int,
) -> KinectParams:
    """Fit the ``kinect`` parameters to the real fit-half means `target` (module doc, step 4).

    `grid` holds each parameter's candidate values (``grasp.depth_model.grid``).
    """
    # From the ideal camera: exact steel, no blur, white noise, no holes.
    params = KinectParams(
        steel_gain=1.0,
        steel_bias_mm=0.0,
        blur_px=0.0,
        noise_levels=float(camera["depth_noise"]),
        noise_correlation_px=0.0,
        white_levels=0.0,
        invalid_edge=0.0,
        invalid_core=0.0,
        edge_px=edge_px,
        jpeg_quality=jpeg_quality,
    )
    key = (seed, "grasp", "depth-model", "fit-noise")

    def means_of(candidate: KinectParams, subset=fields, wanted=None):
        trial = {**camera, "model": "kinect", "kinect": asdict(candidate)}
        return _means(synthetic_statistics(subset, trial, settings, key, wanted))

    def search(names: tuple[str, ...], statistics, subset=fields):
        nonlocal params
        candidates = [
            replace(params, **dict(zip(names, map(float, values), strict=True)))
            for values in itertools.product(*(grid[n] for n in names))
        ]
        # One task per worker: the scenes are pickled once per task, not once per candidate.
        chunks = [candidates[i::jobs] for i in range(jobs)]
        losses = Parallel(n_jobs=jobs)(
            delayed(_candidate_losses)(
                chunk, subset, camera, settings, key, statistics, target, spread
            )
            for chunk in chunks
        )
        flat = {
            id(c): loss
            for chunk, ls in zip(chunks, losses, strict=True)
            for c, loss in zip(chunk, ls, strict=True)
        }
        params = candidates[int(np.argmin([flat[id(c)] for c in candidates]))]

    def polish(names: tuple[str, ...], statistics, subset):
        # Nelder-Mead from the grid's best, on the same noise draws (common random numbers),
        # the values kept within the grid's range.
        nonlocal params
        low = np.array([min(grid[n]) for n in names])
        high = np.array([max(grid[n]) for n in names])

        def loss(x):
            candidate = replace(params, **dict(zip(names, np.clip(x, low, high), strict=True)))
            return _candidate_losses(
                [candidate], subset, camera, settings, key, statistics, target, spread
            )[0]

        start = np.array([getattr(params, n) for n in names])
        steps = np.maximum((high - low) / 20, 1e-3)
        simplex = np.vstack([start, start + np.diag(steps)])
        best = minimize(
            loss,
            start,
            method="Nelder-Mead",
            options={"initial_simplex": simplex, "xatol": 1e-3, "fatol": 1e-4, "maxfev": 150},
        )
        params = replace(
            params, **dict(zip(names, map(float, np.clip(best.x, low, high)), strict=True))
        )

    shape = fields[0].height.shape
    bare = [Field(np.zeros(shape), np.full(shape, -1), np.ones(shape, bool), [])] * 4
    noise = ("noise_levels", "noise_correlation_px", "white_levels")
    search(noise[:2], NOISE_STATISTICS, bare)
    search(noise[2:], NOISE_STATISTICS, bare)
    polish(noise, NOISE_STATISTICS, bare)
    steel = ("steel_gain", "steel_bias_mm")
    for _ in range(2):
        search(("blur_px",), ("edge_rise_depth",))
        search(steel, STEEL_STATISTICS)
    polish(steel, STEEL_STATISTICS, fields)
    # Holes: each rate's invalid share and edge share are linear in it; two probes at known
    # rates give the 2 x 2 system for the rates that meet the real invalid and edge shares.
    holes = frozenset({"invalid_instrument", "invalid_edge_share"})
    probes = []
    for rates in (
        {"invalid_edge": 0.1, "invalid_core": 0.0},
        {"invalid_edge": 0.0, "invalid_core": 0.01},
    ):
        measured = means_of(replace(params, **rates), wanted=holes)
        probes.append((measured["invalid_instrument"], measured["invalid_edge_share"]))
    system = np.array([[f for f, _ in probes], [f * share for f, share in probes]])
    wanted_shares = np.array(
        [target["invalid_instrument"], target["invalid_instrument"] * target["invalid_edge_share"]]
    )
    scales, _ = nnls(system, wanted_shares)
    return replace(
        params,
        invalid_edge=float(min(1.0, 0.1 * scales[0])),
        invalid_core=float(min(1.0, 0.01 * scales[1])),
    )


def _candidate_losses(candidates, subset, camera, settings, key, statistics, target, spread):
    losses = []
    for candidate in candidates:
        trial = {**camera, "model": "kinect", "kinect": asdict(candidate)}
        results = synthetic_statistics(subset, trial, settings, key, frozenset(statistics))
        losses.append(_loss(_means(results), target, spread, statistics))
    return losses


def _interval(values: np.ndarray, resamples: int, confidence: float, stream) -> list[float]:
    values = values[np.isfinite(values)]
    draws = stream.integers(0, len(values), (resamples, len(values)))
    return list(percentile_interval(values[draws].mean(axis=1), confidence=confidence))


def _patches(results, per_scene: int, stream) -> np.ndarray:
    drawn = []
    for result in results:
        patches = result[1] if isinstance(result, tuple) else result["patches"]
        take = min(per_scene, len(patches))
        drawn.append(stream.choice(patches, take, replace=False))
    return np.concatenate(drawn)


def run(cfg: DictConfig) -> dict:
    """Stage entry: measure, split, fit, match, write (module doc)."""
    grasp = OmegaConf.to_container(cfg.grasp, resolve=True)
    model_cfg = grasp["depth_model"]
    settings = ds.Settings.from_config(model_cfg["measure"])
    raw = Path(cfg.paths.raw)
    folder = raw / SEGMENTATION_DIR / "image_original"
    if not folder.is_dir():
        raise ValueError(f"{folder}: missing; run stage download first")
    jobs = int(cfg.jobs)
    real = Parallel(n_jobs=jobs)(
        delayed(real_scene)(raw, k, settings, model_cfg["regions"])
        for k in tqdm(ORIGINALS, desc="real depth scenes")
    )
    qualities = sorted({ds.jpeg_quality(folder / f"depth_{k}.jpg") for k in ORIGINALS})
    if len(qualities) != 1:
        raise ValueError(f"{folder}: depth images written at several JPEG qualities {qualities}")
    order = rng(int(cfg.seed), "grasp", "depth-model", "split").permutation(len(real))
    halves = {"fit": sorted(order[: len(real) // 2]), "test": sorted(order[len(real) // 2 :])}
    table = {
        half: {n: np.array([real[i]["statistics"][n] for i in rows]) for n in ds.STATISTICS}
        for half, rows in halves.items()
    }
    target = {n: float(np.nanmean(v)) for n, v in table["fit"].items()}
    spread = {n: float(max(np.nanstd(v), 1e-3)) for n, v in table["fit"].items()}
    count, grow, seed = (
        int(model_cfg["scenes_per_kind"]),
        int(model_cfg["hull_grow_px"]),
        int(cfg.seed),
    )
    margin = int(model_cfg["regions"]["margin_px"])
    jobs_list = [
        (kind, k, split)
        for split in ("fit", "test")
        for kind in ("isolated", "pile")
        for k in range(count)
    ]
    cast = Parallel(n_jobs=jobs)(
        delayed(synthetic_field)(kind, k, grasp, seed, split, grow, margin)
        for kind, k, split in tqdm(jobs_list, desc="synthetic depth scenes")
    )
    fields = {
        split: [f for f, (_, _, s) in zip(cast, jobs_list, strict=True) if s == split]
        for split in ("fit", "test")
    }
    fitted = fit(
        fields["fit"],
        grasp["camera"],
        settings,
        target,
        spread,
        model_cfg["grid"],
        seed,
        qualities[0],
        settings.edge_px,
        jobs,
    )
    kinect_camera = {**grasp["camera"], "model": "kinect", "kinect": asdict(fitted)}
    ideal_camera = {**grasp["camera"], "model": "ideal"}
    key = (seed, "grasp", "depth-model", "test-noise")
    synthetic = {
        "kinect": synthetic_statistics(fields["test"], kinect_camera, settings, key),
        "ideal": synthetic_statistics(fields["test"], ideal_camera, settings, key),
    }
    resamples, confidence = (
        int(model_cfg["bootstrap"]["resamples"]),
        float(model_cfg["bootstrap"]["confidence"]),
    )
    stream = rng(seed, "grasp", "depth-model", "bootstrap")
    match, real_summary = {}, {}
    for name in ds.STATISTICS:
        values = table["test"][name]
        interval = _interval(values, resamples, confidence, stream)
        finite = values[np.isfinite(values)]
        scene_range = [float(v) for v in np.percentile(finite, [2.5, 97.5])]
        real_summary[name] = {
            "range": scene_range,
            "mean": float(np.nanmean(values)),
            "interval": interval,
            "sd": float(np.nanstd(values)),
            "n": int(np.isfinite(values).sum()),
            "fit_mean": target[name],
        }
        if name in REAL_ONLY:
            continue
        entry = {}
        for model, results in synthetic.items():
            mean = _means(results)[name]
            entry[model] = {
                "mean": mean,
                "inside": bool(scene_range[0] <= mean <= scene_range[1]),
                "in_mean_interval": bool(interval[0] <= mean <= interval[1]),
            }
        match[name] = entry
    per_scene = int(model_cfg["ks_patches_per_scene"])
    ks_stream = rng(seed, "grasp", "depth-model", "ks")
    real_patches = _patches([real[i] for i in halves["test"]], per_scene, ks_stream)
    ks = {
        model: float(
            scipy_stats.ks_2samp(real_patches, _patches(results, per_scene, ks_stream)).pvalue
        )
        for model, results in synthetic.items()
    }
    out = {
        "real": real_summary,
        "synthetic": {m: _means(r) for m, r in synthetic.items()},
        "passed": {
            m: _inside(match, m) == len(match) and ks[m] > float(model_cfg["ks_alpha"])
            for m in synthetic
        },
        "match": match,
        "ks_p": ks,
        "parameters": asdict(fitted),
        "jpeg_quality": qualities[0],
        "split": {h: [int(ORIGINALS[i]) for i in rows] for h, rows in halves.items()},
        "scenes": {"real": len(real), "synthetic_per_kind_and_half": count},
    }
    write_json(cfg.paths.grasp_depth_model, out)
    depth_figure(
        raw,
        fields["test"],
        kinect_camera,
        ideal_camera,
        seed,
        Path(cfg.paths.grasp_figures) / "depth_model.png",
    )
    return {
        "metrics": {
            "ks_p_kinect": ks["kinect"],
            "ks_p_ideal": ks["ideal"],
            "inside_kinect": _inside(match, "kinect"),
            "inside_ideal": _inside(match, "ideal"),
            "statistics": len(match),
        },
        "artifacts": [cfg.paths.grasp_depth_model],
    }


def _inside(match: dict, model: str) -> int:
    return sum(m[model]["inside"] for m in match.values())

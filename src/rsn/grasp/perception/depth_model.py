"""How the rig's depth camera turns a height field into an 8-bit depth image.

Two image formations (``grasp.camera.model``):

``ideal``
    The exact ray-cast height plus white read-out noise:
    ``level = offset + h_mm * levels_per_mm + N(0, depth_noise)``, rounded and clipped to
    1..255. What the rig used before it was matched to the dataset; kept for comparison.
``kinect``
    A structured-light camera of the Kinect v1 kind, in the order the device forms its image,
    every parameter fitted on the dataset's own depth images (stage ``grasp_depth_model``,
    :mod:`rsn.grasp.perception.depth_statistics`):

    1. *Steel.* Polished steel returns the projected speckle specularly; where it reads at
       all it reads a washed-out height, ``steel_gain * h + steel_bias_mm`` on instrument
       pixels (the bias may be negative: a specular return from behind the surface).
    2. *Correlation window.* The device finds each pixel's disparity by correlating a window
       of the speckle pattern (about 9 x 9 px), so depth is a local average of the height
       field: a Gaussian of ``blur_px`` (Khoshelham & Elberink 2012, sec. 3; the lateral
       noise of Nguyen, Izadi & Lovell 2012 is the same effect at edges).
    3. *Noise.* Disparity errors are shared by overlapping windows, so most of the noise is
       smooth over a few pixels: white noise filtered by a Gaussian of
       ``noise_correlation_px``, scaled to ``noise_levels`` std (the axial noise of Nguyen et
       al. 2012, ~1.4 mm at 0.7 m; the ICL-NUIM and BlenSor simulators add noise in
       disparity and smooth it the same way); on top, white read-out noise of
       ``white_levels`` std.
    4. *Quantisation* to 8-bit levels, ``offset + h_mm * levels_per_mm``, rounded.
    5. *Holes.* Pixels with no reading (0): a share ``invalid_edge`` of the tray pixels within
       ``edge_px`` outside an instrument's outline (the projector's shadow beside an edge: the
       projector sits 7.5 cm beside the IR camera, so a step occludes the pattern on the
       tray next to it) and ``invalid_core`` of the instrument's own pixels (specular
       dropouts).
    6. *JPEG* at ``jpeg_quality``, as the dataset's ``depth_N.jpg`` are written.

The robot reads heights back with the same ``offset`` and ``levels_per_mm`` whatever the model
(it knows its camera's encoding, not its errors).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import cv2
import numpy as np

MODELS = ("ideal", "kinect")


@dataclass(frozen=True)
class KinectParams:
    """The fitted parameters of the ``kinect`` model (``grasp.camera.kinect``; module doc)."""

    steel_gain: float
    steel_bias_mm: float
    blur_px: float
    noise_levels: float
    noise_correlation_px: float
    white_levels: float
    invalid_edge: float
    invalid_core: float
    edge_px: int
    jpeg_quality: int

    @classmethod
    def from_config(cls, cfg) -> KinectParams:
        """From the ``grasp.camera.kinect`` mapping (any mapping with these keys)."""
        values = {f.name: cfg[f.name] for f in fields(cls)}
        values = {k: float(v) for k, v in values.items()}
        values["edge_px"] = int(values["edge_px"])
        values["jpeg_quality"] = int(values["jpeg_quality"])
        for name in (
            "blur_px",
            "noise_levels",
            "noise_correlation_px",
            "white_levels",
        ):
            if values[name] < 0:
                raise ValueError(f"grasp.camera.kinect.{name}={values[name]}: must be >= 0")
        for name in ("invalid_edge", "invalid_core"):
            if not 0 <= values[name] <= 1:
                raise ValueError(f"grasp.camera.kinect.{name}={values[name]}: must be in [0, 1]")
        if not 1 <= values["jpeg_quality"] <= 100:
            raise ValueError(
                f"grasp.camera.kinect.jpeg_quality={values['jpeg_quality']}: must be in 1..100"
            )
        return cls(**values)


def depth_image(
    height: np.ndarray,
    label: np.ndarray,
    camera: dict,
    rng: np.random.Generator,
) -> np.ndarray:
    """The camera's 8-bit depth image of a height field (module doc).

    Parameters
    ----------
    height : (H, W) float64
        Height above the tray, metres (:func:`rsn.grasp.perception.camera.heightmap`).
    label : (H, W) int64
        Instrument seen at each pixel, -1 for the bare tray.
    camera : dict
        The ``grasp.camera`` mapping: ``model``, ``depth_offset``, ``depth_levels_per_mm``,
        ``depth_noise`` (ideal) and ``kinect`` (:class:`KinectParams`).
    rng : numpy.random.Generator
        The noise stream.

    Returns
    -------
    (H, W) uint8
        Depth levels, larger = nearer; 0 = no reading.

    Raises
    ------
    ValueError
        For an unknown ``camera["model"]``.
    """
    model = camera["model"]
    offset, per_mm = float(camera["depth_offset"]), float(camera["depth_levels_per_mm"])
    if model == "ideal":
        levels = offset + height * 1000 * per_mm
        levels += rng.normal(0.0, camera["depth_noise"], levels.shape)
        return np.clip(np.round(levels), 1, 255).astype(np.uint8)
    if model != "kinect":
        raise ValueError(f"grasp.camera.model={model!r}: must be one of {', '.join(MODELS)}")
    return kinect_image(
        height,
        label,
        KinectParams.from_config(camera["kinect"]),
        rng,
        offset=offset,
        levels_per_mm=per_mm,
    )


def kinect_image(
    height: np.ndarray,
    label: np.ndarray,
    params: KinectParams,
    rng: np.random.Generator,
    *,
    offset: float,
    levels_per_mm: float,
) -> np.ndarray:
    """The ``kinect`` image formation (module doc, steps 1-6); shapes as :func:`depth_image`."""
    steel = label >= 0
    height_mm = height * 1000.0
    read = np.where(steel, params.steel_gain * height_mm + params.steel_bias_mm, height_mm)
    read = _gaussian(read, params.blur_px)
    noise = rng.standard_normal(read.shape)
    if params.noise_correlation_px > 0:
        noise = _gaussian(noise, params.noise_correlation_px)
        noise /= max(float(noise.std()), 1e-12)
    noise = params.noise_levels * noise + params.white_levels * rng.standard_normal(read.shape)
    levels = np.clip(np.round(offset + read * levels_per_mm + noise), 1, 255)
    holes = _holes(steel, params, rng)
    levels[holes] = 0
    image = levels.astype(np.uint8)
    ok, encoded = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, params.jpeg_quality])
    if not ok:
        raise ValueError("the depth image could not be JPEG-encoded")
    return cv2.imdecode(encoded, cv2.IMREAD_GRAYSCALE)


def _gaussian(image: np.ndarray, sigma: float) -> np.ndarray:
    if sigma <= 0:
        return image.astype(float)
    return cv2.GaussianBlur(image.astype(np.float64), (0, 0), sigma, borderType=cv2.BORDER_REFLECT)


def _holes(steel: np.ndarray, params: KinectParams, rng: np.random.Generator) -> np.ndarray:
    if not steel.any() or (params.invalid_edge == 0 and params.invalid_core == 0):
        return np.zeros(steel.shape, bool)
    kernel = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * params.edge_px + 1,) * 2)
    rim = (cv2.dilate(steel.astype(np.uint8), kernel) > 0) & ~steel
    draw = rng.random(steel.shape)
    return (rim & (draw < params.invalid_edge)) | (steel & (draw < params.invalid_core))


def camera_settings(camera: dict, fitted: str | Path) -> dict:
    """The ``grasp.camera`` mapping a stage looks with: under ``model: kinect`` with the
    parameters stage ``grasp_depth_model`` fitted (its JSON at `fitted`, key ``parameters``).

    Raises
    ------
    ValueError
        For an unknown model, or naming `fitted` when it is missing or holds no valid
        parameters.
    """
    model = camera.get("model")
    if model not in MODELS:
        raise ValueError(f"grasp.camera.model={model!r}: must be one of {', '.join(MODELS)}")
    if model == "ideal":
        return dict(camera)
    path = Path(fitted)
    if not path.is_file():
        raise ValueError(f"{path}: missing; run stage grasp_depth_model first")
    try:
        parameters = json.loads(path.read_text(encoding="utf-8"))["parameters"]
        return {**camera, "kinect": asdict(KinectParams.from_config(parameters))}
    except (json.JSONDecodeError, KeyError, TypeError) as error:
        raise ValueError(f"{path}: no valid kinect parameters ({error})") from None

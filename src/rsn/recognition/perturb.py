"""What a real recognition pad does to the camera's picture, at graded strength.

Each perturbation is a function of a BGR ``(H, W, 3)`` uint8 image and a strength, applied to a
test image before the chain (the model never trains on it):

* ``pad_replicate`` / ``pad_flat``: the camera framed wider than the dataset's crop; ``px``
  pixels added on every side, replicating the border or in the pad's median colour;
* ``translate``: the instrument ``px`` pixels further right and down, the uncovered strip
  replicated from the border; ``crop``: ``px`` pixels cut off the top and the left;
* ``zoom_out`` / ``zoom_in``: the picture resized by a factor below / above 1 (the camera
  farther / nearer);
* ``brightness``: the exposure times a gain; ``gamma``: ``255 (I / 255) ** gamma``;
* ``blur``: a Gaussian of standard deviation ``sigma`` px (focus); ``jpeg``: re-encoded at
  quality ``q``; ``noise``: Gaussian sensor noise of standard deviation ``sigma`` grey levels,
  drawn from a seed fixed per image;
* the light of a robot cell, its geometry drawn per image from the seed:
  ``shadow_hard`` / ``shadow_soft``: a cast shadow (the arm's: a half-plane, a band or an
  ellipse, anywhere on the pad, over the instrument or beside it) multiplying the light by
  ``1 - strength``, its edge a step (anti-aliased) or a penumbra (Gaussian, ``sigma`` 6-12 px);
  ``gradient``: the light falling linearly from 1 to ``1 - strength`` across the pad in a random
  direction; ``specular``: a highlight on the steel (a Gaussian spot, ``sigma`` 3-7 px, adding up
  to ``255 * strength`` on a pixel far from the pad's colour); ``colour_temp``: a warmer or cooler
  light (red times ``1 + strength`` and blue times ``1 - strength``, or the reverse).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from rsn.seeding import int_seed

KINDS = (
    "pad_replicate",
    "pad_flat",
    "translate",
    "crop",
    "zoom_out",
    "zoom_in",
    "brightness",
    "gamma",
    "blur",
    "jpeg",
    "noise",
    "shadow_hard",
    "shadow_soft",
    "gradient",
    "specular",
    "colour_temp",
)
LIGHTING = KINDS[-5:]
# Penumbra of a soft shadow (Gaussian sigma, px): an arm 0.3-0.6 m above the pad under a lamp
# of a few centimetres gives a blur of this order on a 300 px picture of the pad.
_SOFT_SIGMA_PX = (6.0, 12.0)
_SPOT_SIGMA_PX = (3.0, 7.0)


def perturb(image: np.ndarray, kind: str, strength: float, *, seed: int) -> np.ndarray:
    """`image` under perturbation `kind` at `strength` (module docstring).

    Parameters
    ----------
    image : (H, W, 3) uint8
    kind : str
        One of :data:`KINDS`.
    strength : float
        Pixels (pad, translate, crop), factor (zoom, brightness), exponent (gamma), standard
        deviation (blur px, noise grey levels), JPEG quality, or the lighting's darkening /
        highlight / colour shift (a fraction, below 1 except ``specular``).
    seed : int, keyword-only
        The seed of the noise and of the lighting's geometry (the other perturbations are
        deterministic).

    Returns
    -------
    (H', W', 3) uint8
    """
    if image.ndim != 3 or image.dtype != np.uint8:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {image.shape} {image.dtype}")
    if kind not in KINDS:
        raise ValueError(f"unknown perturbation {kind!r}; known: {', '.join(KINDS)}")
    if kind in ("pad_replicate", "pad_flat", "translate", "crop"):
        px = int(strength)
        if px < 0 or 2 * px >= min(image.shape[:2]):
            raise ValueError(f"{kind} by {px} px does not fit a {image.shape[:2]} image")
        if kind == "pad_replicate":
            return cv2.copyMakeBorder(image, px, px, px, px, cv2.BORDER_REPLICATE)
        if kind == "pad_flat":
            colour = [float(v) for v in np.median(image.reshape(-1, 3), axis=0)]
            return cv2.copyMakeBorder(image, px, px, px, px, cv2.BORDER_CONSTANT, value=colour)
        if kind == "translate":
            shift = np.float32([[1, 0, px], [0, 1, px]])
            size = (image.shape[1], image.shape[0])
            return cv2.warpAffine(image, shift, size, borderMode=cv2.BORDER_REPLICATE)
        return np.ascontiguousarray(image[px:, px:])
    if strength <= 0:
        raise ValueError(f"{kind} strength {strength} must be positive")
    if kind in LIGHTING:
        return _lit(image, kind, strength, np.random.default_rng(seed))
    if kind in ("zoom_out", "zoom_in"):
        if (strength < 1) != (kind == "zoom_out"):
            raise ValueError(f"{kind} by {strength}: zoom_out takes factors < 1, zoom_in > 1")
        interpolation = cv2.INTER_AREA if strength < 1 else cv2.INTER_LINEAR
        return cv2.resize(image, None, fx=strength, fy=strength, interpolation=interpolation)
    if kind == "brightness":
        return cv2.convertScaleAbs(image, alpha=strength)
    if kind == "gamma":
        table = np.clip(np.rint(255 * (np.arange(256) / 255.0) ** strength), 0, 255)
        return cv2.LUT(image, table.astype(np.uint8))
    if kind == "blur":
        return cv2.GaussianBlur(image, (0, 0), sigmaX=strength)
    if kind == "jpeg":
        ok, data = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, int(strength)])
        if not ok:
            raise ValueError(f"JPEG encoding at quality {strength} failed")
        return cv2.imdecode(data, cv2.IMREAD_COLOR)
    rng = np.random.default_rng(seed)
    noisy = image.astype(np.float32) + rng.normal(0.0, strength, image.shape).astype(np.float32)
    return np.clip(np.rint(noisy), 0, 255).astype(np.uint8)


def _lit(image: np.ndarray, kind: str, strength: float, rng: np.random.Generator) -> np.ndarray:
    # The lighting kinds: a gain per pixel (shadow, gradient, colour) or an added spot.
    if kind != "specular" and strength >= 1:
        raise ValueError(f"{kind} strength {strength} must be below 1 (a fraction of the light)")
    height, width = image.shape[:2]
    picture = image.astype(np.float32)
    if kind == "colour_temp":
        sign = rng.choice([-1.0, 1.0])
        gains = np.float32([1 - sign * strength, 1.0, 1 + sign * strength])  # B, G, R
        return _to_uint8(picture * gains)
    ys, xs = np.mgrid[0:height, 0:width].astype(np.float32)
    if kind == "specular":
        spot = _steel_pixel(image, rng)
        sigma = rng.uniform(*_SPOT_SIGMA_PX)
        glow = np.exp(-((xs - spot[1]) ** 2 + (ys - spot[0]) ** 2) / (2 * sigma**2))
        return _to_uint8(picture + (255 * strength) * glow[..., None])
    angle = rng.uniform(0, 2 * np.pi)
    # Signed distance along a random direction from a random point of the central 60 %.
    cx, cy = rng.uniform(0.2, 0.8) * width, rng.uniform(0.2, 0.8) * height
    along = (xs - cx) * np.cos(angle) + (ys - cy) * np.sin(angle)
    if kind == "gradient":
        span = float(along.max() - along.min())
        light = 1 - strength * (along - along.min()) / span
        return _to_uint8(picture * light[..., None])
    shape = rng.choice(["half_plane", "band", "ellipse"])
    side = min(height, width)
    if shape == "half_plane":
        inside = along
    elif shape == "band":
        inside = rng.uniform(0.1, 0.25) * side - np.abs(along)
    else:
        across = -(xs - cx) * np.sin(angle) + (ys - cy) * np.cos(angle)
        a, b = rng.uniform(0.25, 0.45) * side, rng.uniform(0.15, 0.3) * side
        # Approximately the signed distance (px) to the ellipse's boundary, positive inside.
        inside = (1 - np.sqrt((along / a) ** 2 + (across / b) ** 2)) * min(a, b)
    # Fraction of the pixel in shadow: a 1 px ramp (anti-aliased step) or a Gaussian penumbra.
    if kind == "shadow_hard":
        cover = np.clip(inside + 0.5, 0, 1)
    else:
        sigma = rng.uniform(*_SOFT_SIGMA_PX)
        cover = cv2.GaussianBlur((inside > 0).astype(np.float32), (0, 0), sigmaX=sigma)
    return _to_uint8(picture * (1 - strength * cover)[..., None])


def _steel_pixel(image: np.ndarray, rng: np.random.Generator) -> tuple[int, int]:
    # A seeded pick among the pixels farthest from the median colour (the instrument's): the
    # highlight is a reflection of the lamp on the steel, not on the matte pad.
    distance = np.linalg.norm(
        image.astype(np.float32) - np.median(image.reshape(-1, 3), axis=0), axis=2
    )
    ys, xs = np.nonzero(distance >= np.quantile(distance, 0.99))
    k = rng.integers(len(ys))
    return int(ys[k]), int(xs[k])


def _to_uint8(picture: np.ndarray) -> np.ndarray:
    return np.clip(np.rint(picture), 0, 255).astype(np.uint8)


@dataclass(frozen=True)
class Perturbation:
    """One cell of the grid as a picklable ``transform(image, row)`` for
    :func:`rsn.recognition.extract.describe_store` (the noise seed derives from `seed` and the
    row, so every image gets its own noise and a rerun the same)."""

    kind: str
    strength: float
    seed: int

    def __call__(self, image: np.ndarray, row: int) -> np.ndarray:
        return perturb(
            image,
            self.kind,
            self.strength,
            seed=int_seed(self.seed, "recognition-perturb", self.kind, row),
        )

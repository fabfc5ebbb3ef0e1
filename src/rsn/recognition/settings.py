"""The recognition chain's settings, built once from ``cfg.recognition`` as frozen dataclasses.

Each section of ``conf/recognition`` that the chain reads has one class here, and
:class:`ChainSettings` holds them all; code past the stage's entry point takes these objects,
never the raw config (so a misspelt key fails once, when the settings are built).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

BACKGROUND_METHODS = ("ring", "robust", "shading", "chromatic")


def _pick(cls: type, section: Mapping[str, Any], **casts: Any) -> dict[str, Any]:
    missing = [f.name for f in fields(cls) if f.name not in section]
    if missing:
        raise ValueError(f"{cls.__name__}: the config section lacks {missing}")
    return {f.name: casts.get(f.name, lambda v: v)(section[f.name]) for f in fields(cls)}


@dataclass(frozen=True)
class BackgroundSettings:
    """``recognition.background``: the empty-pad model and the foreground mask.

    Attributes
    ----------
    method : {"ring", "robust", "shading", "chromatic"}
        How the empty pad is reconstructed (:mod:`rsn.recognition.background`).
    ring_px, inset_px : int
        The ``ring`` method's border ring: width, and distance from the image border.
    fit_step_px : int
        The ``robust`` method fits on every `fit_step_px`-th pixel of each row and column.
    outlier_sigmas : float
        The ``robust`` method: pixels farther from the field than this many robust standard
        deviations are not pad (the instrument, its shadow, the pad's dark edge).
    iterations : int
        The ``robust`` method's refits, each on the previous fit's inliers.
    denoise_px : int
        The ``robust``, ``shading`` and ``chromatic`` methods pass the picture through a
        median filter of this side first.
    shading_window_px, shading_scale : int
        The ``shading`` method's light: a median of this side (px), computed on the picture
        shrunk by `shading_scale` (:func:`rsn.recognition.pad_fit.pad_light`).
    shading_tolerance, shading_min_fraction : float
        ``shading`` relights a picture when its light departs from the smooth field by more
        than `shading_tolerance` (a fraction) over more than `shading_min_fraction` of it.
        ``chromatic`` uses the same light, test and relighting.
    chroma_exclude_sigmas, chroma_near_sigmas : float
        ``chromatic``: pixels whose chromaticity lies farther than this many robust standard
        deviations from the pad's are left out of the light's median / are evidence of
        the instrument.
    chroma_near_px : int
        ``chromatic``: a relit foreground pixel lies within this distance (px) of evidence.
    chroma_variance_scale : float
        ``chromatic``: the relit model's variance is this times the relit pad's spread.
    chroma_clip_sigmas : float
        ``chromatic``: outside the mask, the relit scene is clipped to the relit grey +- this
        many standard deviations of the model.
    chroma_edge_tolerance : float
        ``chromatic``: where the shrunk light's 3x3 maximum and minimum differ by more than
        this fraction of the maximum (a shadow's border), a relit foreground pixel must be
        chromatic evidence itself.
    chroma_flat_ratio : float
        ``chromatic``: a picture not relit whose smooth field's darkest grey is below this
        fraction of its brightest is divided by the field (a strong gradient).
    var_threshold : float
        MOG2's squared Mahalanobis distance beyond which a pixel is foreground.
    smooth_px : int
        Closing then opening with an ellipse of this size.
    """

    method: str
    ring_px: int
    inset_px: int
    fit_step_px: int
    outlier_sigmas: float
    iterations: int
    denoise_px: int
    shading_window_px: int
    shading_scale: int
    shading_tolerance: float
    shading_min_fraction: float
    chroma_exclude_sigmas: float
    chroma_near_sigmas: float
    chroma_near_px: int
    chroma_variance_scale: float
    chroma_clip_sigmas: float
    chroma_edge_tolerance: float
    chroma_flat_ratio: float
    var_threshold: float
    smooth_px: int

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> BackgroundSettings:
        """From the ``recognition.background`` node (any mapping with these keys)."""
        values = _pick(
            cls,
            section,
            method=str,
            ring_px=int,
            inset_px=int,
            fit_step_px=int,
            outlier_sigmas=float,
            iterations=int,
            denoise_px=int,
            shading_window_px=int,
            shading_scale=int,
            shading_tolerance=float,
            shading_min_fraction=float,
            chroma_exclude_sigmas=float,
            chroma_near_sigmas=float,
            chroma_near_px=int,
            chroma_variance_scale=float,
            chroma_clip_sigmas=float,
            chroma_edge_tolerance=float,
            chroma_flat_ratio=float,
            var_threshold=float,
            smooth_px=int,
        )
        if values["method"] not in BACKGROUND_METHODS:
            raise ValueError(
                f"recognition.background.method={values['method']!r}: expected one of "
                f"{BACKGROUND_METHODS}"
            )
        return cls(**values)


@dataclass(frozen=True)
class RoiSettings:
    """``recognition.roi``: the options of :func:`rsn.recognition.roi.extract_roi`."""

    min_area_px: int
    blob_fraction: float
    group_px: int
    edge_band_px: int
    margin_px: int

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> RoiSettings:
        """From the ``recognition.roi`` node."""
        return cls(**_pick(cls, section, blob_fraction=float))

    def options(self) -> dict[str, Any]:
        """The keyword arguments of :func:`rsn.recognition.roi.extract_roi`."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class HogSettings:
    """``recognition.hog`` or ``recognition.roi_hog``: the options of
    :func:`rsn.recognition.features.hog_descriptor` (``size_wh`` is width x height)."""

    size_wh: tuple[int, int]
    cell_px: int
    block_cells: int
    bins: int

    @classmethod
    def from_config(cls, section: Mapping[str, Any]) -> HogSettings:
        """From a ``recognition.hog`` / ``recognition.roi_hog`` node."""
        return cls(**_pick(cls, section, size_wh=lambda v: tuple(int(x) for x in v)))

    def options(self) -> dict[str, Any]:
        """The keyword arguments of :func:`rsn.recognition.features.hog_descriptor`."""
        return {f.name: getattr(self, f.name) for f in fields(self)}

    @property
    def length(self) -> int:
        """Length of the descriptor."""
        width, height = self.size_wh
        blocks = (width // self.cell_px - self.block_cells + 1) * (
            height // self.cell_px - self.block_cells + 1
        )
        return blocks * self.block_cells**2 * self.bins


@dataclass(frozen=True)
class FeatureSettings:
    """``recognition.hog``, ``.efd`` and ``.roi_hog``: the three features of one image.

    Attributes
    ----------
    hog : HogSettings
        The whole-image HOG, computed on the centre canvas `canvas_hw` (height, width).
    canvas_hw : (int, int)
    efd_order : int
        Harmonics of the elliptic Fourier descriptor.
    roi_hog : HogSettings
    """

    hog: HogSettings
    canvas_hw: tuple[int, int]
    efd_order: int
    roi_hog: HogSettings

    @classmethod
    def from_config(cls, recognition: Mapping[str, Any]) -> FeatureSettings:
        """From the ``recognition`` node (its hog, efd and roi_hog sections)."""
        return cls(
            hog=HogSettings.from_config(recognition["hog"]),
            canvas_hw=tuple(int(v) for v in recognition["hog"]["canvas_hw"]),
            efd_order=int(recognition["efd"]["order"]),
            roi_hog=HogSettings.from_config(recognition["roi_hog"]),
        )

    def sizes(self) -> dict[str, int]:
        """Length of each feature vector: ``{"hog", "efd", "roi_hog"}``."""
        return {"hog": self.hog.length, "efd": 4 * self.efd_order, "roi_hog": self.roi_hog.length}


@dataclass(frozen=True)
class ChainSettings:
    """Everything the chain image -> foreground -> ``R`` -> features reads."""

    background: BackgroundSettings
    roi: RoiSettings
    features: FeatureSettings

    @classmethod
    def from_config(cls, recognition: Mapping[str, Any]) -> ChainSettings:
        """From the ``recognition`` node (background, roi, hog, efd and roi_hog sections)."""
        return cls(
            background=BackgroundSettings.from_config(recognition["background"]),
            roi=RoiSettings.from_config(recognition["roi"]),
            features=FeatureSettings.from_config(recognition),
        )

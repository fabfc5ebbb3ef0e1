"""The light of a robot cell: the lighting perturbations, and the shadow-invariant foreground."""

import dataclasses

import cv2
import numpy as np
import pytest
from conftest import PAD_BGR, STEEL_BGR, background_settings, instrument_mask, pad_image

from rsn.recognition import background
from rsn.recognition.background import (
    fit_pad,
    fit_pad_foreground,
    fit_pad_scene,
    foreground_mask,
    foreground_scene,
)
from rsn.recognition.features import to_gray
from rsn.recognition.pad_fit import (
    RELIT_LEVEL,
    chroma_distortion,
    chroma_reference,
    full_light,
    light_edges,
    pad_light,
    robust_pad_frame,
    shrink,
    under_light,
    unexplained,
)
from rsn.recognition.perturb import LIGHTING, Perturbation, perturb

ROBUST = background_settings("robust", var_threshold=45)
SHADING = dataclasses.replace(ROBUST, method="shading")
CHROMATIC = dataclasses.replace(ROBUST, method="chromatic")


def _iou(mask, truth):
    mask, truth = mask > 0, truth > 0
    return (mask & truth).sum() / (mask | truth).sum()


def _shadowed(image, *, darkening, rows=None, columns=None):
    # A hard cast shadow over the given rows/columns: the light times (1 - darkening).
    out = image.astype(np.float64)
    everything = slice(None)
    out[rows or everything, columns or everything] *= 1 - darkening
    return np.clip(np.rint(out), 0, 255).astype(np.uint8)


def _flat(height=120, width=160, colour=PAD_BGR):
    return np.full((height, width, 3), colour, np.uint8)


# --- perturbations -----------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["shadow_hard", "shadow_soft", "gradient"])
def test_a_shadow_or_gradient_only_darkens_and_by_at_most_the_strength(kind):
    image = _flat()
    out = perturb(image, kind, 0.4, seed=3)
    ratio = out.astype(float) / image
    assert ratio.max() <= 1.0 + 1e-9
    # Somewhere the full darkening is reached (to the rounding of uint8), never beyond it.
    assert ratio.min() == pytest.approx(0.6, abs=0.01)
    assert np.array_equal(out, perturb(image, kind, 0.4, seed=3))  # seeded
    assert not np.array_equal(out, perturb(image, kind, 0.4, seed=4))  # geometry per seed


def test_a_hard_shadow_has_a_step_edge_and_a_soft_one_a_penumbra():
    image = _flat()
    for seed in range(6):
        hard = perturb(image, "shadow_hard", 0.5, seed=seed)[..., 0].astype(float) / PAD_BGR[0]
        soft = perturb(image, "shadow_soft", 0.5, seed=seed)[..., 0].astype(float) / PAD_BGR[0]
        between = lambda r: np.mean((r > 0.52) & (r < 0.98))  # noqa: E731
        # A step leaves only the anti-aliased pixels in between; a 6-12 px penumbra many.
        assert between(hard) < 0.03
        assert between(soft) > 2 * between(hard)


def test_colour_temperature_is_a_gain_on_red_and_blue():
    image = _flat()
    out = perturb(image, "colour_temp", 0.1, seed=0).astype(float)
    gains = out[0, 0] / np.asarray(PAD_BGR, float)
    assert gains[1] == pytest.approx(1.0)
    assert sorted([gains[0], gains[2]]) == pytest.approx([0.9, 1.1], abs=0.01)


def test_a_specular_highlight_lies_on_the_steel():
    image = pad_image(200, 260, 0, angle_deg=20, seed=1)
    truth = instrument_mask(200, 260, 0, angle_deg=20) > 0
    for seed in range(5):
        out = perturb(image, "specular", 1.0, seed=seed)
        added = out.astype(int).sum(axis=2) - image.astype(int).sum(axis=2)
        peak = np.unravel_index(np.argmax(added), added.shape)
        assert truth[peak]
        assert out[peak].min() == 255  # saturated


def test_lighting_strengths_out_of_range_are_refused():
    with pytest.raises(ValueError, match="below 1"):
        perturb(_flat(), "shadow_hard", 1.0, seed=0)
    with pytest.raises(ValueError, match="positive"):
        perturb(_flat(), "gradient", 0.0, seed=0)
    assert set(LIGHTING) == {"shadow_hard", "shadow_soft", "gradient", "specular", "colour_temp"}
    # The grid's callable: every row its own geometry, a rerun the same.
    cell = Perturbation("shadow_hard", 0.4, seed=7)
    assert np.array_equal(cell(_flat(), 3), cell(_flat(), 3))
    assert not np.array_equal(cell(_flat(), 3), cell(_flat(), 4))


# --- the relit picture and the shading foreground ----------------------------------------------


def test_relit_removes_a_hard_shadow_and_a_colour_cast_from_a_flat_pad():
    image = _shadowed(_flat(), darkening=0.5, columns=slice(70, None))
    image = np.clip(image * np.array([0.9, 1.0, 1.1]), 0, 255).astype(np.uint8)
    light = full_light(image, pad_light(image, window_px=41, scale=4))
    out = under_light(image, light).astype(int)
    # Away from the edge (the bilinear enlargement blurs it over ~scale px) the pad is grey
    # RELIT_LEVEL whatever its light and colour; at the edge a band of a few px.
    away = np.ones(image.shape[1], bool)
    away[70 - 6 : 70 + 6] = False
    assert np.abs(out[:, away] - RELIT_LEVEL).max() <= 2
    assert np.abs(out[:, ~away] - RELIT_LEVEL).max() <= 0.5 * RELIT_LEVEL


def test_relit_keeps_the_instrument_ratio_to_the_pad():
    image = pad_image(200, 260, 2, angle_deg=30, seed=2)
    truth = instrument_mask(200, 260, 2, angle_deg=30) > 0
    light = full_light(image, pad_light(image, window_px=41, scale=4))
    out = under_light(image, light).astype(float)
    expected = RELIT_LEVEL * image[truth].astype(float) / np.asarray(PAD_BGR, float)
    # The steel's mean colour relit: its ratio to the pad times the relit grey.
    assert out[truth].mean(axis=0) == pytest.approx(expected.mean(axis=0), rel=0.05)


def test_relit_refuses_a_window_smaller_than_three_shrunk_pixels():
    with pytest.raises(ValueError, match="window_px >= 3"):
        pad_light(_flat(), window_px=8, scale=4)
    with pytest.raises(ValueError, match="positive"):
        unexplained(_flat(12, 16), _flat(), tolerance=0)


def test_the_smooth_field_explains_a_gradient_not_a_shadow():
    # The share of the pad whose light the quadratic field misses: none of a linear gradient
    # (a quadratic fits it); of a shadow over half the pad, more than the gate's 0.2 (the
    # field's compromise misses some of the lit half too).
    image = pad_image(236, 300, 2, angle_deg=20, seed=4)
    ramp = np.linspace(1.0, 0.6, 300)[None, :, None]
    gradient = np.clip(image * ramp, 0, 255).astype(np.uint8)
    shadow = _shadowed(image, darkening=0.3, columns=slice(150, None))
    missed = {}
    for name, lit in (("gradient", gradient), ("shadow", shadow)):
        frame, _ = robust_pad_frame(lit, step_px=4, outlier_sigmas=3.0, iterations=2)
        light = pad_light(lit, window_px=41, scale=4)
        missed[name] = unexplained(light, frame, tolerance=0.05)
    assert missed["gradient"] < 0.05
    assert 0.4 < missed["shadow"] < 0.8


def test_the_instrument_is_cut_from_the_relit_picture():
    # R of a shadowed instrument carries no shadow edge: the scene is the relit picture, grey
    # RELIT_LEVEL on the pad on both sides of the edge.
    image = _shadowed(
        pad_image(236, 300, 0, angle_deg=10, seed=3), darkening=0.5, rows=slice(118, None)
    )
    model, mask, scene = fit_pad_scene(image, SHADING)
    pad_pixels = cv2.dilate(mask, np.ones((9, 9), np.uint8)) == 0
    assert np.median(scene[:100][pad_pixels[:100]]) == pytest.approx(RELIT_LEVEL, abs=2)
    assert np.median(scene[140:][pad_pixels[140:]]) == pytest.approx(RELIT_LEVEL, abs=2)
    assert np.array_equal(fit_pad_scene(image, ROBUST)[2], image)  # robust: as it is


@pytest.mark.parametrize("settings", [SHADING, CHROMATIC], ids=["shading", "chromatic"])
def test_the_scene_is_the_picture_as_it_is_relit_not_its_denoised_copy(settings):
    # Steel with fine detail (a bright dot, 40 levels up, on every third row and column) under
    # a shadow: the median the model's picture passes removes every dot (at most 4 of its 25
    # pixels); the scene keeps them, relit by the same light as the steel around them.
    image = pad_image(236, 300, 4, angle_deg=0, seed=4)
    outline = instrument_mask(236, 300, 4, angle_deg=0)
    rows, columns = np.indices(outline.shape)
    dots = (outline > 0) & (rows % 3 == 0) & (columns % 3 == 0)
    image[dots] = np.asarray(STEEL_BGR) + 40
    shadowed = _shadowed(image, darkening=0.5, columns=slice(None, 120))
    model, _, scene = fit_pad_scene(shadowed, settings)
    assert model.shading is not None
    # Compared inside the steel, 3 px from its outline, in the light (columns 160-199).
    steel = (cv2.erode(outline, np.ones((7, 7), np.uint8)) > 0) & (columns >= 160) & (columns < 200)
    grey = to_gray(scene).astype(float)
    assert grey[dots & steel].mean() - grey[~dots & steel].mean() > 25
    denoised = to_gray(cv2.medianBlur(shadowed, 5)).astype(float)
    assert abs(denoised[dots & steel].mean() - denoised[~dots & steel].mean()) < 2


def test_the_relit_variance_is_the_lit_pads():
    # Relighting divides a shadow's noise by its light: the pad under the lamp (the brighter
    # half of the light) has the noise of a clean picture, sigma 3; the shadow's is 7.5.
    rng = np.random.default_rng(2)
    light = np.full((120, 160, 3), 220, np.uint8)
    light[:, 80:] = 88
    noise = np.where(np.arange(160)[None, :, None] < 80, 3.0, 7.5)
    picture = np.clip(np.rint(RELIT_LEVEL + rng.normal(0, 1, (120, 160, 3)) * noise), 0, 255)
    variance = background._lit_pad_variance(picture.astype(np.uint8), light, 4)
    assert variance == pytest.approx(9.0, rel=0.15)


def test_light_edges_lie_along_a_step_of_the_light_only():
    light = np.full((30, 40, 3), 200, np.uint8)
    assert not light_edges(light, tolerance=0.1, size_hw=(120, 160)).any()
    light[:, 20:] = 150
    edges = light_edges(light, tolerance=0.1, size_hw=(120, 160))
    # Shrunk columns 19 and 20 see both sides in their 3x3: full columns 76-83.
    assert edges[:, 76:84].all() and not edges[:, :76].any() and not edges[:, 84:].any()
    assert not light_edges(light, tolerance=0.3, size_hw=(120, 160)).any()
    with pytest.raises(ValueError, match="tolerance"):
        light_edges(light, tolerance=0.0, size_hw=(120, 160))


def test_a_shrunk_picture_given_gives_the_same_light():
    image = _shadowed(pad_image(236, 300, 2, seed=3), darkening=0.4, columns=slice(150, None))
    exclude = instrument_mask(236, 300, 2) > 0
    for left_out in (None, exclude):
        assert np.array_equal(
            pad_light(image, window_px=41, scale=4, exclude=left_out, shrunk=shrink(image, 4)),
            pad_light(image, window_px=41, scale=4, exclude=left_out),
        )


def test_the_shading_model_is_robust_unless_the_light_has_a_shadow():
    # A clean picture keeps the robust model (same mask); a shadowed one gets the relit
    # model, which relights every frame it is given: the same mask as the fit's own.
    image = pad_image(236, 300, 1, angle_deg=-15, seed=6)
    truth = instrument_mask(236, 300, 1, angle_deg=-15)
    clean = fit_pad(image, SHADING)
    assert clean.shading is None
    assert np.array_equal(
        fit_pad_foreground(image, SHADING)[1], fit_pad_foreground(image, ROBUST)[1]
    )
    # (An edge along the shaft within half a window of it, rows 100 on, still leaves a sliver
    # of relit pad along the edge: IoU ~0.65, the known failure the README reports.)
    shadowed = _shadowed(image, darkening=0.5, rows=slice(None, 140))
    model = fit_pad(shadowed, SHADING)
    assert model.shading == (41, 4)
    mask = foreground_mask(model, shadowed, smooth_px=SHADING.smooth_px)
    assert _iou(mask, truth) >= 0.9
    assert np.array_equal(mask, fit_pad_foreground(shadowed, SHADING)[1])


def test_relighting_is_unmoved_by_a_warmer_lamp():
    image = _shadowed(
        pad_image(236, 300, 3, angle_deg=40, seed=7), darkening=0.4, rows=slice(150, None)
    )
    _, clean = fit_pad_foreground(image, SHADING)
    warm = cv2.convertScaleAbs(image * np.array([0.85, 1.0, 1.15]))
    model, lit = fit_pad_foreground(warm, SHADING)
    assert model.shading is not None
    assert _iou(lit, clean) >= 0.9


# --- the chromatic foreground ------------------------------------------------------------------


def _soft_band(image, *, rows, darkening, sigma_px):
    # A band of shadow over `rows`, its edges Gaussian penumbras of `sigma_px`.
    band = np.zeros(image.shape[:2], np.float32)
    band[rows] = 1.0
    cover = cv2.GaussianBlur(band, (0, 0), sigmaX=sigma_px)
    return np.clip(np.rint(image * (1 - darkening * cover)[..., None]), 0, 255).astype(np.uint8)


def test_a_shadow_keeps_the_pads_chromaticity_and_the_steel_stands_apart():
    # A shadow multiplies B, G and R by one gain: the shadowed pad's chromaticity is the lit
    # pad's (both within the noise: 99th percentile below 4 robust sigmas), the steel's lies
    # ~10 sigmas away on either side of the edge (log B/G: 0.056 on the pad, -0.082 on it).
    image = pad_image(236, 300, 2, angle_deg=20, seed=3)
    truth = instrument_mask(236, 300, 2, angle_deg=20) > 0
    shadowed = _shadowed(image, darkening=0.5, columns=slice(150, None))
    centre, spread = chroma_reference(shadowed, step_px=4)
    assert centre[0] == pytest.approx(np.log((PAD_BGR[0] + 1) / (PAD_BGR[1] + 1)), abs=0.01)
    distortion = chroma_distortion(shadowed, centre, spread)
    assert distortion.shape == truth.shape and distortion.dtype == np.float32
    lit = np.zeros(truth.shape, bool)
    lit[:, :150] = True
    for side in (lit, ~lit):
        assert np.quantile(distortion[~truth & side], 0.99) < 4
        assert np.quantile(distortion[truth & side], 0.05) > 8


def test_the_pads_light_leaves_the_excluded_steel_out_of_its_median():
    # A steel bar along a shadow edge, on the lit side: in a window over the edge the bar and
    # the shadow outnumber the lit pad, so the median takes the bar's grey for the light
    # (relit, the bar would be pad). Left out, the light there is the lit pad's, exactly.
    image = _shadowed(_flat(), darkening=0.5, columns=slice(100, None))
    bar = np.zeros(image.shape[:2], np.uint8)
    bar[:, 84:96] = 255
    image[bar > 0] = STEEL_BGR
    tipped = pad_light(image, window_px=41, scale=4)
    light = pad_light(image, window_px=41, scale=4, exclude=bar)
    # Shrunk columns 21-23 are the bar's (84-95 px), 25 on the shadow's. The checkerboard
    # balances each window to a pixel: at column 23, next to the edge, every other row the
    # shadow wins by one.
    assert (tipped[:, 22:24, 0] == STEEL_BGR[0]).all()
    assert (light[:, :23] == PAD_BGR).all()
    assert np.isin(light[:, 23, 0], [PAD_BGR[0], np.rint(0.5 * PAD_BGR[0])]).all()
    assert np.abs(light[:, 26:].astype(int) - np.rint(0.5 * np.asarray(PAD_BGR))).max() <= 1


@pytest.mark.parametrize("settings", [SHADING, CHROMATIC], ids=["shading", "chromatic"])
@pytest.mark.parametrize(("kind", "angle_deg"), [(2, 20.0), (1, -15.0), (0, 40.0)])
def test_the_shadow_aware_mask_survives_a_hard_shadow_across_the_instrument(
    settings, kind, angle_deg
):
    # A synthetic instrument on the pad, a hard shadow halving the light over the right 45 %
    # of the picture (across the instrument): the shadow-aware mask is the known instrument;
    # the quadratic field's outlines the shadow (the quadratic background's failure). (For
    # chromatic, where the edge crosses the steel, steel takes the bilinear light, a ramp 4 px
    # wide: a few px of it are lost there, IoU 0.89-0.95 against shading's 0.87-0.89; without
    # the edge rule, pad along the edge joins it, 0.80-0.94.)
    height, width = 236, 300
    image = pad_image(height, width, kind, angle_deg=angle_deg, seed=5)
    truth = instrument_mask(height, width, kind, angle_deg=angle_deg)
    shadowed = _shadowed(image, darkening=0.5, columns=slice(165, None))
    _, new = fit_pad_foreground(shadowed, settings)
    _, old = fit_pad_foreground(shadowed, ROBUST)
    assert _iou(new, truth) >= 0.85
    assert _iou(old, truth) < 0.2
    _, clean = fit_pad_foreground(image, settings)
    assert _iou(clean, truth) >= 0.9


def test_the_chromatic_mask_survives_a_shadow_edge_along_the_shaft():
    # shading's known failure: a shadow edge along the shaft within half a median window
    # (rows up to 100; the shaft runs over rows ~98-138): the steel tips the lit side's
    # median, a sliver of relit pad joins the mask. Left out of the median, it does not.
    image = pad_image(236, 300, 1, angle_deg=-15, seed=6)
    truth = instrument_mask(236, 300, 1, angle_deg=-15)
    shadowed = _shadowed(image, darkening=0.5, rows=slice(None, 100))
    assert _iou(fit_pad_foreground(shadowed, SHADING)[1], truth) < 0.75
    assert _iou(fit_pad_foreground(shadowed, CHROMATIC)[1], truth) >= 0.82


def test_the_chromatic_mask_drops_the_strips_of_a_wide_penumbra():
    # A 50 px band of shadow with 10 px penumbras, away from the instrument: the median rounds
    # the band's profile, and the relit pad along both edges is a bright or dark strip of the
    # pad's own chromaticity. shading keeps the strips (IoU ~0.24), chromatic drops them.
    center = (150, 60)
    image = pad_image(236, 300, 2, angle_deg=0, seed=8, center=center)
    truth = instrument_mask(236, 300, 2, angle_deg=0, center=center)
    band = _soft_band(image, rows=slice(130, 180), darkening=0.6, sigma_px=10)
    assert fit_pad(band, CHROMATIC).chroma is not None
    assert _iou(fit_pad_foreground(band, SHADING)[1], truth) < 0.5
    assert _iou(fit_pad_foreground(band, CHROMATIC)[1], truth) >= 0.95


def test_the_chromatic_model_is_robust_unless_the_light_has_a_shadow():
    # A clean picture keeps the robust model: the same mask, bit for bit (the clean images,
    # hence the trained model, are untouched). A shadowed one gets the chromatic model, which
    # relights and bounds every frame it is given: the same mask as the fit's own.
    image = pad_image(236, 300, 3, angle_deg=25, seed=9)
    clean = fit_pad(image, CHROMATIC)
    assert clean.shading is None and clean.chroma is None
    assert np.array_equal(
        fit_pad_foreground(image, CHROMATIC)[1], fit_pad_foreground(image, ROBUST)[1]
    )
    shadowed = _shadowed(image, darkening=0.4, columns=slice(None, 120))
    model = fit_pad(shadowed, CHROMATIC)
    assert model.shading == (41, 4) and model.chroma is not None
    mask = foreground_mask(model, shadowed, smooth_px=CHROMATIC.smooth_px)
    assert np.array_equal(mask, fit_pad_foreground(shadowed, CHROMATIC)[1])
    # ... and the same scene, relit by the frame's own light.
    scene = foreground_scene(model, shadowed, smooth_px=CHROMATIC.smooth_px)[1]
    assert np.array_equal(scene, fit_pad_scene(shadowed, CHROMATIC)[2])
    truth = instrument_mask(236, 300, 3, angle_deg=25)
    assert _iou(mask, truth) >= 0.9


def test_the_chromatic_model_flattens_a_steep_gradient_and_nothing_clean():
    # The light falling linearly from 1 to 0.4 across the pad: the quadratic field explains it
    # (no shadow), its darkest point is 0.4 of its brightest (below chroma_flat_ratio 0.85),
    # so the picture is divided by it: the pad is grey RELIT_LEVEL at both ends, the steel
    # found as on the clean picture. A clean picture (the field within 6 % of flat) is not.
    image = pad_image(236, 300, 2, angle_deg=-20, seed=11)
    truth = instrument_mask(236, 300, 2, angle_deg=-20)
    assert fit_pad(image, CHROMATIC).flat is None
    ramp = np.linspace(1.0, 0.4, 300)[None, :, None]
    lit = np.clip(np.rint(image * ramp), 0, 255).astype(np.uint8)
    model, mask, scene = fit_pad_scene(lit, CHROMATIC)
    assert model.flat is not None and model.shading is None
    for end in (scene[:, :40], scene[:, -40:]):
        assert np.median(end.reshape(-1, 3), axis=0) == pytest.approx([RELIT_LEVEL] * 3, abs=2)
    assert _iou(mask, truth) >= 0.95
    assert np.array_equal(mask, foreground_mask(model, lit, smooth_px=CHROMATIC.smooth_px))

# @package _global_
# The whole pipeline on a handful of originals, for CI and a first look: about 5 minutes on 2 cores.
# One section per concern.
profile:
  name: smoke
augment:
  segmentation:
    originals: [1, 2, 3, 4, 5, 6]
  recognition:
    originals_per_class: 4
segmentation:
  # 3 folds: the variant's inner CV needs at least 2 training folds.
  folds: 3
  patches:
    per_class: 30
  baselines:
    frames_per_original: 1
    examples: 2
    grabcut:
      # Smoke checks the plumbing: grabCut at full resolution costs ~10 s a frame.
      scale: 0.5
      seed_radii: [16, 40]
      iterations: [1, 2]
    snake:
      candidates:
        geodesic:
          checkpoints: [15, 40]
        chan_vese:
          checkpoints: [5, 20]
        parametric:
          radii: [40, 80]
          max_num_iter: 30
  proposed_plus:
    windows: [1, 7]
  bootstrap:
    resamples: 200
    thresholds: 100
grasp:
  trials_per_instrument: 1
  # The depth model on 2 synthetic scenes per kind and half (its real side is every scene).
  depth_model:
    scenes_per_kind: 2
    bootstrap:
      resamples: 200
  validation:
    scenes: 6
  studies:
    powered:
      scenes_per_type: 1
      batch_size: 1
    sensitivity:
      scenes_per_type: 1
      added_angles_deg: [0, 15]
  analysis:
    dose_resamples: 100
  # Two trays on a small budget: 3 attempts each (0.1 x 31).
  tray:
    trays: 2
    attempts_per_instrument: 0.1
    snapshot_every: 2
    bootstrap:
      resamples: 200
  bench:
    plate_tilts_deg: [0, 10, 20]
    azimuths: 4
    instrument_tilts_deg: [10]
    instrument_azimuths: [0]
recognition:
  folds: 2
  bootstrap:
    resamples: 200
  # A small grid: one image per original, one strength per kind (the middle one).
  robustness:
    images_per_original: 1
    inner_folds: 2
    perturbations:
      pad_replicate: [20]
      pad_flat: [20]
      translate: [10]
      crop: [10]
      zoom_out: [0.9]
      zoom_in: [1.1]
      brightness: [0.75]
      gamma: [1.5]
      blur: [2.0]
      jpeg: [60]
      noise: [8]
      shadow_hard: [0.4]
      shadow_soft: [0.4]
      gradient: [0.4]
      specular: [0.6]
      colour_temp: [0.1]
  # The whole-image HOG's length drives the evaluation's cost (AdaBoost, SVMs): smoke checks
  # the plumbing with a shorter one (720-d instead of 1,728-d).
  hog:
    size_wh: [48, 40]

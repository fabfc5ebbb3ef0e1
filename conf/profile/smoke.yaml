# @package _global_
# The whole pipeline on a handful of originals, for CI and a first look: under 2 minutes.
# One section per concern.
profile:
  name: smoke
augment:
  segmentation:
    originals: [1, 2, 3, 4, 5, 6]
  recognition:
    originals_per_class: 4
segmentation:
  folds: 2
  patches:
    per_class: 40
  baselines:
    frames_per_original: 1
    examples: 2
    grabcut:
      seed_radii: [8, 24, 40]
    snake:
      checkpoints: [10, 30, 60]
  report:
    examples: 2
grasp:
  trials_per_instrument: 2
recognition:
  folds: 2

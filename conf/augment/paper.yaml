# Data augmentation of the paper's "Experiments" section.
segmentation:
  # "each image was distorted by rotating in 8 angles (0 to 360 stepped by 45)"
  angles: [0, 45, 90, 135, 180, 225, 270, 315]
  # Originals (1..60) to keep; null keeps all. The smoke profile keeps a few.
  originals: null
  # Measure every sample against the authors' image_rotated/ counterpart (PSNR, label IoU).
  compare_with_published: true
recognition:
  # Which recognition set later stages use: the authors' 3,200 images, or ours made from their
  # 100 originals by the paper's recipe.
  use: regenerated
  angles: [0, 45, 90, 135, 180, 225, 270, 315]
  mirror: true
  # Eq. 7: alpha_i ~ N(0, pca_sigma); the paper (after Krizhevsky et al.) uses 0.1.
  pca_sigma: 0.1
  # Originals per class to keep (of 20); null keeps all.
  originals_per_class: null
  # X of X_Y.jpg; the dataset names none: read off the pictures (3 has Babcock's round
  # fenestrated jaws, 4 a hemostat's pointed ones).
  class_names: [scalpel, retractor, scissors, babcock_forceps, hemostat]
  # Eq. 7 output. true: min-max stretch the shifted image to [0, 255], as the authors'
  # published files are (measured: gain 1.13/1.42/1.70 at q10/median/q90, theirs 1.13/1.42/1.68).
  # false: shift, round and clip (the paper's text read literally): with the eigenvalues of
  # [0, 255] pixels, about a tenth of the lit images then come out half white.
  pca_rescale: true
  # Rotation geometry, matched to the authors' variants (rsn.augment.variants docstring):
  # fill "mean" = the original's mean colour (theirs) or "black"; centre "integer" =
  # (W // 2, H // 2) (theirs) or "exact" = ((W - 1) / 2, (H - 1) / 2).
  fill: mean
  centre: integer
  # Duplicate originals (the same picture published twice, or the same pose put back nearly in
  # place) share one cross-validation group (rsn.augment.duplicates). Within a class: instrument
  # masks (pixels > foreground_threshold grey levels from the class's median image) with
  # IoU >= iou after the best alignment: the second mask mirrored (if mirror) and turned about
  # its centroid by -max_angle..max_angle degrees in steps of angle_step, then moved by at most
  # max_shift px on each axis. Across classes: grey 64x48 thumbnails correlating >= cross_class.
  # IoUs of the published originals form a continuum (no gap) from 1 down; 0.75 merges the
  # same-pose pairs (scalpel 7/9 0.90, Babcock 7/10 0.79, scissors 1/15
  # 0.77), the next pair is 0.73.
  duplicates:
    foreground_threshold: 30
    iou: 0.75
    max_shift: 20
    max_angle: 6
    angle_step: 1.5
    mirror: true
    cross_class: 0.95

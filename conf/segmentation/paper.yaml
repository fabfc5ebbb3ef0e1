# Instrument pack segmentation ("Instrument Pack Segmentation" section and its experiment).
# Every stage of the segmentation concern reads only this group (plus `seed` and `paths`).

# Experiment: 10-fold cross-validation over the 480 augmented frames.
folds: 10
# Both splits are always evaluated and reported: "grouped" (the default reading, listed first)
# deals whole originals to folds, so no original has rotations in both training and test;
# "ungrouped" deals frames one by one, as a plain 90/10 split of the 480 frames would.
# Worker processes: the top-level `jobs` (not a hashed param).

mayo:
  # "Mayo Segmentation": Otsu's threshold on the raw depth, then the most rectangular contour.
  # "otsu" is the paper's; "triangle" (cv2.THRESH_TRIANGLE) is offered because Otsu splits the
  # tray itself when its depth range is wide (its IoU is reported beside Otsu's either way).
  threshold: otsu
  # Rectangularity is read as contour area / rotated-bounding-box area (the paper's "ratio of
  # width to height" would be an aspect ratio); candidates must cover this share of the frame.
  min_area_fraction: 0.05

patches:
  # "Instrument Pack Segmentation Experiment": N = 100 random w x w patches, w = 16, per class
  # per training image, each window wholly inside its class (ground truth, within M_mayo).
  size: 16
  per_class: 100

codebook:
  # Eq. 3: a GMM with K = 10 per class. The paper does not name the covariance type: "diag"
  # (a full 106 x 106 covariance costs ~10x more per EM step for the same clustering role).
  components: 10
  covariance_type: diag
  reg_covar: 1.0e-3
  max_iter: 200
  # Deviation for speed: EM runs on this many random patches of the class (null: all of them,
  # the paper's); every patch is then assigned to its component for the histograms.
  fit_patches: 12000
  # Eq. 5: added to both weighted likelihoods so an unseen bin is 1 rather than 0/0.
  epsilon: 1.0e-9

baselines:
  # The comparison's frames: this many rotations of each original, drawn at random, so every
  # fold's test set holds some (null: all 8). grabCut and the snakes cost seconds a frame, the
  # proposed method milliseconds; every method is compared on these frames, and the proposed
  # method is also reported on all frames.
  frames_per_original: 1
  # Frames (of the comparison set) whose masks are kept and drawn in the example figure.
  examples: 4
  grabcut:
    # Working resolution (1: the full frame; at 0.5 grabCut loses ~0.1 max F1).
    scale: 1.0
    # Swept for the PR curve: radius (px) of the marker disc at each pile's centroid pixel.
    # Below ~4 px grabCut's foreground model has too few pixels to grow.
    seed_radii: [8, 16, 32, 48]
    # Candidates, chosen per outer fold on its training frames: iterations, all read off one
    # run per radius (GC_EVAL continues from the colour models).
    iterations: [1, 2, 3]
  snake:
    # Working resolution of every snake (lengths below are full-resolution px, sigmas working
    # px). 0.5, not 1: at full resolution a contour must travel twice as many pixels on four
    # times as many, ~8x the cost, and the geodesic snake scored the same there (0.56-0.58
    # against 0.57 at 0.5).
    scale: 0.5
    # Candidates, chosen per outer fold on its training frames; each has the same number of
    # operating points (its swept list), which trace the PR curve.
    candidates:
      # The paper's [39]: morphological geodesic active contour, balloon outwards from a disc at
      # each pile's marker, stopped by inverse_gaussian_gradient(gray, alpha, sigma) edges.
      geodesic:
        kind: geodesic
        seed_radius: 16
        smoothing: 1
        balloon: 1
        alpha: 100.0
        sigma: 3.0
        checkpoints: [10, 20, 40, 60, 90, 120]
      # Morphological Chan-Vese (two-region intensity model) from the same discs.
      chan_vese:
        kind: chan_vese
        seed_radius: 16
        smoothing: 1
        lambda1: 1.0
        lambda2: 1.0
        checkpoints: [5, 10, 20, 40, 60, 90]
      # The classical snake (skimage active_contour): a circle of each radius around each
      # pile's centroid contracts onto the edges of the Gaussian-smoothed grey image. gamma is
      # the inverse step: skimage's example value (0.001) suits contours of hundreds of px and
      # collapses circles of tens of px onto their centre before any edge can stop them.
      parametric:
        kind: parametric
        radii: [30, 45, 60, 80, 100, 130]
        points: 100
        sigma: 2.0
        alpha: 0.015
        beta: 10.0
        w_edge: 1.0
        gamma: 0.1
        max_num_iter: 100

proposed_plus:
  # The variant (rsn.segmentation.level_maps): eq. 5's ratio, quantised to 8 bits over this
  # log10 range, backprojected, box-averaged, thresholded. Per outer fold, the candidate
  # (M_mayo's depth threshold x box side in px, 1 = no smoothing; a box of side w spreads like
  # a Gaussian of sigma w / sqrt(12): 0.9, 2.0, 3.8, 7.8 px) is chosen by inner CV on the
  # training folds, dealt into `inner_folds` groups (2: half the folds fit, half validate).
  mayo_thresholds: [otsu, triangle]
  windows: [1, 3, 7, 13, 27]
  inner_folds: 2
  log_ratio_range: [-3.0, 3.0]

bootstrap:
  # Intervals of max F1 and AUC (and of paired differences): resample the originals with
  # replacement, each with all of its frames, this many times; percentile intervals.
  resamples: 1000
  confidence: 0.95
  # The proposed method's curve is resampled at about this many of its thresholds (evenly
  # spread in recall, the max-F1 point kept); its point estimates use every threshold.
  thresholds: 400

report:
  # Points kept per PR curve in the plot data (the metrics use every threshold).
  plot_points: 200

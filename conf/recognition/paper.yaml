# Instrument recognition on the pad (paper: "Instrument Recognition" section and the
# "Instrument Recognition Experiment"). Read as cfg.recognition.*.
# The X of X_Y.jpg (the store's `cls`), named by looking at the images: the paper lists
# "scalpel, retractor, scissors, hemostat and forceps" without saying which X is which.
classes: [scalpel, retractor, scissors, babcock_forceps, hemostat]
# "a special 5-fold cross validation, where the original training instance and its augmented
# variants always reside in the same data split": StratifiedGroupKFold on the store's `group`.
folds: 5
# Foreground (the paper's GMM background model [29] of an empty-pad frame). The dataset has no
# empty frame: it is reconstructed per image (rsn.recognition.background), by `method`:
#   ring    a quadratic illumination field fitted to a ring `inset_px` .. `inset_px + ring_px`
#           inside the border (needs the dataset's own crop: the ring must be real pad);
#   robust  border lines without picture (replicated, flat) cut off, the picture through a
#           `denoise_px` median filter, the same field fitted to all of it, refitted `iterations` times on
#           the pixels within `outlier_sigmas` robust sigmas (the instrument drops out), on
#           every `fit_step_px`-th pixel.
#   shading robust, unless the smooth field misses a shadow's worth of the pad's light (a
#           `shading_window_px` median at 1/`shading_scale` size, which keeps shadow edges):
#           then the picture is RELIT, divided per channel by that light (enlarged
#           edge-aware) times a fixed grey, so a cast shadow leaves a uniform pad;
#           MOG2 learns that pad, and R is cut from the relit picture.
# `robust` is the method that recognize_robustness's nested selection (inner grouped CV of each
# outer fold's training folds, mean accuracy over its perturbation grid) chose in all 5 outer
# folds (the framing grid's candidates ring and robust): the procedure "choose on training
# folds", applied to all the data. `ring` is the earlier reconstruction (its table is in the
# README); `shading` is the shadow-aware candidate, not the default until a full run's nested choice
# and recognize_evaluate say so.
background:
  method: robust
  ring_px: 6
  # The ring starts this far in: many images end in a dark line (the pad's edge).
  inset_px: 4
  fit_step_px: 4
  outlier_sigmas: 3.0
  iterations: 2
  # robust and shading: side of the median filter the picture passes before the model.
  denoise_px: 5
  # shading only: the picture is divided by its own light, a median of this side
  # (px) computed on the picture shrunk `shading_scale` times. 41 px is over twice the widest
  # instrument part (~15 px, the box joints) and below the shadows (>= 0.2 of the pad's side).
  shading_window_px: 41
  shading_scale: 4
  # shading relights a picture only when the light departs from the smooth field by more than
  # `shading_tolerance` over more than `shading_min_fraction` of it (else it is `robust`). On
  # 100 published images (one per original) the clean ones miss at most 0.11 of the pad at
  # 0.05, the mildest shadows (darkening 0.2) at least 0.23 (5th percentile): 0.2 between
  # them, read off that statistic, never off an accuracy.
  shading_tolerance: 0.05
  shading_min_fraction: 0.2
  # chromatic only (on the pictures shading relights; the others are robust): chromaticity
  # (log B/G, log R/G), which a cast shadow leaves unchanged, in robust standard deviations of
  # the pad's own. Beyond `chroma_exclude_sigmas` a pixel is left out of the light's
  # median (the steel must not tip it); a relit foreground pixel must lie within
  # `chroma_near_px` of a pixel beyond `chroma_near_sigmas` (a relit strip of the pad's
  # chromaticity along a misjudged light edge is no instrument). Read off the 200 CLEAN test
  # images of `python bench/bench_lighting.py --calibrate` (never a lit image, never an
  # accuracy): beyond 6 sigmas lie 0.6 % of the pad (5: 1.1 %) and 74 % of the robust mask,
  # so at most 1 % of the pad is left out; the bound (3 sigmas, the fit's outlier bound; 96 %
  # of the robust mask beyond it) at 4 px removes 0.7 % of a clean robust mask (3 px: 1.0 %);
  # `chroma_variance_scale` (relit variance over the spread of the lit half of the relit pad)
  # 1.5 makes a clean picture, relit, closest to its robust mask (IoU 0.931, p10 0.887; 1: 0.929
  # / 0.887, 2: 0.920 / 0.882, 3: 0.864 / 0.785; with the whole pad's spread it was 0.907).
  chroma_exclude_sigmas: 6.0
  chroma_near_sigmas: 3.0
  chroma_near_px: 4
  chroma_variance_scale: 1.5
  # chromatic: outside the mask the relit picture the instrument is cut from is clipped to the
  # relit grey +- this many of the model's standard deviations (a mis-relit strip of pad along a
  # shadow edge must not enter R). 3, the fit's outlier bound (`outlier_sigmas`), not tuned.
  chroma_clip_sigmas: 3.0
  # chromatic: where the shrunk light's 3x3 maximum and minimum differ by more than this
  # fraction of the maximum (a shadow's border), a relit foreground pixel must be chromatic
  # evidence itself, not merely near it. 0.1: twice `shading_tolerance` (a light 5 % off the
  # smooth field is a shadow), never tuned on a lit image's accuracy; on the 200 clean test
  # images 0.4 % of a picture lies on such an edge (p90 1.5 %; 0.05: 1.8 %, 0.2: 0).
  chroma_edge_tolerance: 0.1
  # chromatic: a picture not relit whose quadratic field's darkest grey is below this fraction
  # of its brightest is divided by the field (a strong gradient of the lamp). The 200 clean test
  # images of the bench: at least 0.927 (5th percentile 0.942); 0.85 leaves every one as it is.
  chroma_flat_ratio: 0.85
  # MOG2 varThreshold (squared Mahalanobis distance). OpenCV's default 16 keeps the pad's
  # wrinkles in darkened (PCA-lit) images; 45 was chosen by eye on a dozen hard images (dark,
  # overexposed, steel rings), never on accuracy.
  var_threshold: 45
  # Closing then opening with this ellipse (px).
  smooth_px: 7
roi:
  # Blobs below this are no instrument (the smallest instrument, the scalpel, covers ~1500 px).
  min_area_px: 300
  # A second blob of at least this fraction of the largest counts as "several blobs".
  blob_fraction: 0.25
  # Pieces closer than this (px) are one instrument (steel parts near the pad's colour split it).
  group_px: 11
  # Foreground wholly within this distance of one side is the pad's edge (a dark strip along the
  # right border of many forceps/hemostat images), not an instrument.
  edge_band_px: 18
  margin_px: 2
# "image I_t was resized to dimension 72x56, and then 8x8 cell size, 2x2 cells per block and
# 9 orientation bins". 72x56 is width x height (the images are landscape). Search split (RBF SVM
# validation accuracy): 48x40 0.723, 72x56 0.750, 96x72 0.802. 96x72 won but is NOT adopted:
# it nearly doubles the HOG length (3,168) and HOG dominates the evaluation's cost, which would
# break the stage's 5-minute budget; HOG is the baseline, and the paper's size is kept. Before resizing every
# image is cropped (or padded) about its centre to one canvas (height, width) so the feature
# never sees a class's own image size: 216x280 lies 13x17 px inside the smallest image
# (229x297), so a border up to 6 px wide can change without changing the canvas at all.
hog:
  canvas_hw: [216, 280]
  size_wh: [72, 56]
  cell_px: 8
  block_cells: 2
  bins: 9
# "the first 3 orders of Fourier coefficients" (pyefd, in R's upright frame, see features.py).
# Search split: order 1 0.864, 2 0.903, 3 0.941, 4 0.936, 6 0.913, 8 0.916, 10 0.914: 3 chosen
# (the paper's value).
efd:
  order: 3
# "the ROI image R was resized to 24x48" (width x height: R is upright), HOG as above.
# Search split: 16x32 0.919, 24x48 0.947 (the paper's), 32x48 0.938, 32x64 0.950, 40x64 0.992,
# 40x80 0.981, 48x96 0.983. 40x64 is NOT adopted: the search split is fold 0's training part,
# which holds the test images of folds 1-4, so a value chosen there is tuned on test folds.
# The paper's 24x48 stays (grouped CV: 0.975 RBF SVM, against 0.976 at 40x64).
roi_hog:
  size_wh: [24, 48]
  cell_px: 8
  block_cells: 2
  bins: 9
# "linear SVM, rbf-kernel SVM, Decision Tree, Random Forest and Adaboost ... default
# hyper-parameters"; one-vs-rest for the SVMs (libsvm's own multiclass is one-vs-one), the trees
# and boosting are multiclass by construction. Order = Figure 14's bars.
classifiers: [linear_svm, rbf_svm, decision_tree, random_forest, adaboost]
# Hyperparameter search "on a separated split": the training folds of CV fold `outer_fold`,
# split again by group; `validation_fraction` of their groups score each trial.
search:
  outer_fold: 0
  validation_fraction: 0.25
  classifier: rbf_svm
  features: [hog, efd, roi_hog]
# Group-bootstrap intervals (resampling originals with all their variants) of every accuracy.
bootstrap:
  resamples: 2000
# Stage recognize_robustness: the search's best feature with its classifier, trained on clean
# training folds, scored on perturbed test images (rsn.recognition.perturb), for every
# background `candidates` method and for the one chosen per outer fold by `inner_folds`-fold
# grouped CV of its training folds (the first candidate wins ties). `ring` (the earlier default)
# left the candidates when the lighting cells came: every candidate costs the whole grid, and the stage's
# budget (4 min) holds two; its last table is in the README. `shading` left them when
# `chromatic` came (the same gate and relighting, with chromatic evidence); its last table is
# in docs/recognition.md.
robustness:
  candidates: [robust, chromatic]
  # Variants per original perturbed (a seeded draw of its 32): 200 images per cell.
  images_per_original: 2
  inner_folds: 3
  # Strengths, mild to strong; the middle one is the goal's "middle strength".
  # pad_*, translate, crop: px; zoom_*, brightness: factor; gamma: exponent; blur: sigma px;
  # jpeg: quality; noise: sigma in grey levels. The light of a robot cell, the
  # geometry drawn per image from `seed`: shadow_*: darkening under a cast shadow (half-plane,
  # band or ellipse; a step or a 6-12 px penumbra); gradient: the light's fall across the pad;
  # specular: a highlight's peak on the steel (x 255 grey levels); colour_temp: red and blue
  # gains 1 +- strength (warmer or cooler lamp).
  perturbations:
    pad_replicate: [10, 20, 40]
    pad_flat: [10, 20, 40]
    translate: [5, 10, 20]
    crop: [5, 10, 20]
    zoom_out: [0.95, 0.9, 0.8]
    zoom_in: [1.05, 1.1, 1.2]
    brightness: [0.9, 0.75, 0.6]
    gamma: [1.25, 1.5, 2.0]
    blur: [1.0, 2.0, 3.0]
    jpeg: [90, 60, 30]
    noise: [4, 8, 16]
    shadow_hard: [0.2, 0.4, 0.6]
    shadow_soft: [0.2, 0.4, 0.6]
    gradient: [0.2, 0.4, 0.6]
    specular: [0.3, 0.6, 1.0]
    colour_temp: [0.05, 0.1, 0.2]
  # the framing and lighting goals, checked in robustness.json (not paper numbers): every padding
  # cell, every middle strength (lighting too), the strongest of every lighting kind, clean.
  goal:
    padding_kinds: [pad_replicate, pad_flat]
    padding_min: 0.95
    middle_min: 0.93
    clean_min: 0.98
    lighting_kinds: [shadow_hard, shadow_soft, gradient, specular, colour_temp]
    lighting_strongest_min: 0.85

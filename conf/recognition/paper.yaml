# Instrument recognition on the pad (paper: "Instrument Recognition" section and the
# "Instrument Recognition Experiment"). Read as cfg.recognition.*.
# The X of X_Y.jpg (the store's `cls`), named by looking at the images: the paper lists
# "scalpel, retractor, scissors, hemostat and forceps" without saying which X is which.
classes: [scalpel, retractor, scissors, babcock_forceps, hemostat]
# "a special 5-fold cross validation, where the original training instance and its augmented
# variants always reside in the same data split": StratifiedGroupKFold on the store's `group`.
folds: 5
n_jobs: 2
# Foreground (the paper's GMM background model [29] of an empty-pad frame). The dataset has no
# empty frame: it is reconstructed per image from the border ring (rsn.recognition.background).
background:
  ring_px: 6
  # MOG2 varThreshold (squared Mahalanobis distance). OpenCV's default 16 keeps the pad's
  # wrinkles in darkened (PCA-lit) images; 30 was read off the Figure 10 panel, not the scores.
  var_threshold: 30
  # Closing then opening with this ellipse (px).
  smooth_px: 7
roi:
  # Blobs below this are no instrument (the smallest instrument, the scalpel, covers ~1500 px).
  min_area_px: 300
  # A second blob of at least this fraction of the largest counts as "several blobs".
  blob_fraction: 0.25
  # Pieces closer than this (px) are one instrument (steel parts near the pad's colour split it).
  group_px: 11
  margin_px: 2
# "image I_t was resized to dimension 72x56, and then 8x8 cell size, 2x2 cells per block and
# 9 orientation bins". 72x56 is width x height (the images are landscape). Before resizing every
# image is cropped/padded about its centre to one canvas (height, width), the smallest image's
# size, so the feature never sees a class's own image size.
hog:
  canvas_hw: [228, 296]
  size_wh: [72, 56]
  cell_px: 8
  block_cells: 2
  bins: 9
# "the first 3 orders of Fourier coefficients" (pyefd, normalised for rotation and scale).
efd:
  order: 3
# "the ROI image R was resized to 24x48" (width x height: R is upright), HOG as above.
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

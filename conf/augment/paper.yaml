# Data augmentation of the paper's "Experiments" section.
segmentation:
  # "each image was distorted by rotating in 8 angles (0 to 360 stepped by 45)"
  angles: [0, 45, 90, 135, 180, 225, 270, 315]
  # Originals (1..60) to keep; null keeps all. The smoke profile keeps a few.
  originals: null
  # Measure every sample against the authors' image_rotated/ counterpart (PSNR, label IoU).
  compare_with_published: true
  n_jobs: 2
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

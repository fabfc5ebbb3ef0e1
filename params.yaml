paths:
  data: data
  reports: reports
  manifest: manifest/surgical-instrument-dataset.sha256
  dataset_mirror: ../shared/datasets/Surgical-Instrument-Dataset-master.zip
  raw: data/raw
  raw_verified: data/raw.verified.json
  params_check: reports/params_check.json
  augmented: data/augmented
  segmentation_set: data/augmented/segmentation
  recognition_published: data/augmented/recognition_published
  recognition_regenerated: data/augmented/recognition_regenerated
  augment_reports: reports/augment
  segmentation: data/segmentation
  segmentation_proposed: data/segmentation/proposed
  segmentation_grabcut: data/segmentation/grabcut
  segmentation_snake: data/segmentation/snake
  segmentation_proposed_plus: data/segmentation/proposed_plus
  segmentation_cache: data/segmentation/cache
  segmentation_reports: reports/segmentation
  grasp: data/grasp
  grasp_traces: data/grasp/traces
  grasp_trials: data/grasp/trials.csv
  grasp_validation: data/grasp/sigma_validation.csv
  grasp_sensing_bench: data/grasp/sensing_bench.csv
  grasp_memo: data/grasp/memo
  grasp_memo_simulate: data/grasp/memo/simulate
  grasp_memo_tray: data/grasp/memo/tray
  grasp_memo_sensing_bench: data/grasp/memo/sensing_bench
  grasp_reports: reports/grasp
  grasp_logs_check: reports/grasp/logs_check.json
  grasp_sigma: reports/grasp/sigma.json
  grasp_depth_model: reports/grasp/depth_model.json
  grasp_simulation: reports/grasp/simulation.json
  grasp_metrics: reports/grasp/metrics.json
  grasp_pose: reports/grasp/pose.json
  grasp_pile_labels: labels/real_pile_poses.csv
  grasp_figures: reports/grasp/figures
  grasp_tray_attempts: data/grasp/tray_attempts.csv
  grasp_tray: reports/grasp/tray.json
  grasp_tray_figures: reports/grasp/figures
  recognition: data/recognition
  recognition_reports: reports/recognition
  conf: conf
  report_claims: conf/report/claims.yaml
  report_experiments: conf/report/experiments.yaml
  report_figures: conf/report/figures.yaml
  claims: reports/claims.json
  headline: reports/headline.json
  claims_figure: reports/figures/claims.png
  report_html: reports/index.html
  report_md: reports/REPORT.md
dataset:
  repository: tian-zhou/Surgical-Instrument-Dataset
  commit: 4522ac1e20a63e3180bf87368e8a8bdb2d315e08
  timeout_s: 5
  sources:
  - https://github.com/tian-zhou/Surgical-Instrument-Dataset/archive/4522ac1e20a63e3180bf87368e8a8bdb2d315e08.zip
augment:
  segmentation:
    angles:
    - 0
    - 45
    - 90
    - 135
    - 180
    - 225
    - 270
    - 315
    originals: null
    compare_with_published: true
  recognition:
    use: regenerated
    angles:
    - 0
    - 45
    - 90
    - 135
    - 180
    - 225
    - 270
    - 315
    mirror: true
    pca_sigma: 0.1
    originals_per_class: null
    class_names:
    - scalpel
    - retractor
    - scissors
    - babcock_forceps
    - hemostat
    pca_rescale: true
    fill: mean
    centre: integer
    duplicates:
      foreground_threshold: 30
      iou: 0.75
      max_shift: 20
      max_angle: 6
      angle_step: 1.5
      mirror: true
      cross_class: 0.95
segmentation:
  folds: 10
  mayo:
    threshold: otsu
    min_area_fraction: 0.05
  patches:
    size: 16
    per_class: 100
  codebook:
    components: 10
    covariance_type: diag
    reg_covar: 0.001
    max_iter: 200
    fit_patches: 12000
    epsilon: 1.0e-09
  baselines:
    frames_per_original: 1
    examples: 4
    grabcut:
      scale: 1.0
      seed_radii:
      - 8
      - 16
      - 32
      - 48
      iterations:
      - 1
      - 2
      - 3
    snake:
      scale: 0.5
      candidates:
        geodesic:
          kind: geodesic
          seed_radius: 16
          smoothing: 1
          balloon: 1
          alpha: 100.0
          sigma: 3.0
          checkpoints:
          - 10
          - 20
          - 40
          - 60
          - 90
          - 120
        chan_vese:
          kind: chan_vese
          seed_radius: 16
          smoothing: 1
          lambda1: 1.0
          lambda2: 1.0
          checkpoints:
          - 5
          - 10
          - 20
          - 40
          - 60
          - 90
        parametric:
          kind: parametric
          radii:
          - 30
          - 45
          - 60
          - 80
          - 100
          - 130
          points: 100
          sigma: 2.0
          alpha: 0.015
          beta: 10.0
          w_edge: 1.0
          gamma: 0.1
          max_num_iter: 100
  proposed_plus:
    mayo_thresholds:
    - otsu
    - triangle
    windows:
    - 1
    - 3
    - 7
    - 13
    - 27
    inner_folds: 2
    log_ratio_range:
    - -3.0
    - 3.0
  bootstrap:
    resamples: 1000
    confidence: 0.95
    thresholds: 400
  report:
    plot_points: 200
grasp:
  trials_per_instrument: 10
  protocols:
  - olg
  - rg
  - arg
  studies:
    powered:
      scenes_per_type: 50
      batch_size: 10
    sensitivity:
      scenes_per_type: 8
      added_angles_deg:
      - 0
      - 3
      - 6
      - 9
      - 12
      - 15
      protocols:
      - olg
      - rg
  source: sim
  logs: logs/grasp
  standing_fraction: 0.4
  settle_s: 0.5
  dynamic_margin_mm: 30
  validation:
    scenes: 60
  rig:
    time_step: 0.004166666666666667
    solver_iterations: 10
    sample_hz: 5
    guard_hz: 120
    disc_radius: 0.01
    disc_thickness: 0.01
    disc_mass: 0.12
    sensor_radius: 0.008
    sensor_stiffness: 4000.0
    sensor_preload: 2.0
    sensor_gain_spread: 0.1
    sensor_noise: 0.01
    mount_damping: 0.7
    lateral_stiffness: 20000.0
    face_friction: 0.5
    wrist_max_force: 6.0
    wrist_give_speed: 0.05
    face_rings: 3
    magnet:
      holding_force: 25.0
      gap_scale: 0.0006
      material: 0.7
      saturation_thickness: 0.001
      friction: 0.2
      propagation_force: 0.5
      reach: 0.015
  adaptive:
    level_s: 0.3
    sense_s: 0.15
    window_reads: 6
    settle_reads: 6
    start_current: 0.7
    current_step: 0.05
    min_current: 0.15
    clear_s: 0.15
    margin_g: 7.5
    regrasps: 1
    masses_g:
      retractor: 104
      scalpel: 15
      babcock: 37
      scissors: 69
      hemostat: 41
  calibration:
    tilt_deg: 20
    press_mm: 3
    gain_tilts_deg:
    - 1.0
    - 2.0
    - 3.0
  camera:
    model: kinect
    roi:
    - 0.26
    - 0.17
    resolution: 0.001
    depth_offset: 128
    depth_levels_per_mm: 1.0
    depth_noise: 1.0
  depth_model:
    scenes_per_kind: 8
    hull_grow_px: 3
    ks_patches_per_scene: 10
    ks_alpha: 0.05
    regions:
      margin_px: 6
      tray_band: 6
      smooth_px: 41
    measure:
      patch: 8
      edge_profile_px: 10
      edge_spacing_px: 6
      min_step: 4.0
      min_step_grey: 30
      ring_px:
      - 4
      - 14
      edge_px: 3
    grid:
      noise_levels:
      - 0.4
      - 0.6
      - 0.8
      - 1.0
      - 1.2
      - 1.4
      - 1.6
      - 1.8
      - 2.0
      - 2.2
      - 2.4
      - 2.7
      - 3.0
      noise_correlation_px:
      - 0.0
      - 0.5
      - 1.0
      - 1.5
      - 2.0
      - 2.5
      - 3.0
      - 3.5
      - 4.0
      white_levels:
      - 0.0
      - 0.1
      - 0.2
      - 0.3
      - 0.4
      - 0.5
      - 0.6
      - 0.8
      - 1.0
      blur_px:
      - 0.0
      - 0.5
      - 1.0
      - 1.5
      - 2.0
      - 2.5
      - 3.0
      - 3.5
      - 4.0
      - 4.5
      - 5.0
      - 6.0
      steel_gain:
      - 1.0
      steel_bias_mm:
      - -4.0
      - -3.0
      - -2.0
      - -1.5
      - -1.0
      - -0.5
      - 0.0
      - 0.5
      - 1.0
      - 2.0
    bootstrap:
      resamples: 2000
      confidence: 0.95
  pose:
    hough:
      canny_low: 20
      canny_high: 60
      hough_threshold: 15
      min_line_length: 15
      max_line_gap: 3
      angle_bin_deg: 10
    step_mm: 1.5
    max_inset_mm: 12
    patch_mm: 6
    slope_window_mm: 8
    max_tilt_deg: 70
  noise:
    position_mm: 2.0
    angle_deg: 1.0
  control:
    standoff_mm: 20
    approach_mm_s: 25
    accel_mm_s2: 200
    slow_mm: 6
    slow_mm_s: 6
    olg_approach: guarded
    press_mm: 3
    overtravel_mm: 12
    contact_threshold: 0.05
    press_threshold: 0.5
    theta_r_deg: 0
    tolerance_deg: 1.5
    servo_gain: 0.3
    turn_rate_deg_s: 60
    settle_reads: 6
    servo_s: 1.5
    move_s: 0.3
    lift_mm: 80
    lift_s: 0.4
    transfer_s: 0.6
    release_height_mm: 25
  bench:
    plate_tilts_deg:
    - 0
    - 2.5
    - 5
    - 7.5
    - 10
    - 15
    - 20
    - 25
    - 30
    azimuths: 8
    instrument_tilts_deg:
    - 0
    - 5
    - 10
    - 15
    - 20
    instrument_azimuths:
    - 0
    - 90
    goal_max_tilt_deg: 20
  tray:
    trays: 20
    protocols:
    - olg
    - rg
    - arg
    attempts_per_instrument: 3
    overview_resolution: 0.004
    min_pixels: 4
    view_margin_mm: 10
    figure_tray: 0
    snapshot_every: 10
    bootstrap:
      resamples: 2000
      confidence: 0.95
  figure:
    original: 1
    pile: 1
  analysis:
    confidence: 0.95
    dose_resamples: 1000
    light_instrument: scalpel
recognition:
  classes:
  - scalpel
  - retractor
  - scissors
  - babcock_forceps
  - hemostat
  folds: 5
  background:
    method: robust
    ring_px: 6
    inset_px: 4
    fit_step_px: 4
    outlier_sigmas: 3.0
    iterations: 2
    denoise_px: 5
    shading_window_px: 41
    shading_scale: 4
    shading_tolerance: 0.05
    shading_min_fraction: 0.2
    chroma_exclude_sigmas: 6.0
    chroma_near_sigmas: 3.0
    chroma_near_px: 4
    chroma_variance_scale: 1.5
    chroma_clip_sigmas: 3.0
    chroma_edge_tolerance: 0.1
    chroma_flat_ratio: 0.85
    var_threshold: 45
    smooth_px: 7
  roi:
    min_area_px: 300
    blob_fraction: 0.25
    group_px: 11
    edge_band_px: 18
    margin_px: 2
  hog:
    canvas_hw:
    - 216
    - 280
    size_wh:
    - 72
    - 56
    cell_px: 8
    block_cells: 2
    bins: 9
  efd:
    order: 3
  roi_hog:
    size_wh:
    - 24
    - 48
    cell_px: 8
    block_cells: 2
    bins: 9
  classifiers:
  - linear_svm
  - rbf_svm
  - decision_tree
  - random_forest
  - adaboost
  search:
    outer_fold: 0
    validation_fraction: 0.25
    classifier: rbf_svm
    features:
    - hog
    - efd
    - roi_hog
  bootstrap:
    resamples: 2000
  robustness:
    candidates:
    - robust
    - chromatic
    images_per_original: 2
    inner_folds: 3
    perturbations:
      pad_replicate:
      - 10
      - 20
      - 40
      pad_flat:
      - 10
      - 20
      - 40
      translate:
      - 5
      - 10
      - 20
      crop:
      - 5
      - 10
      - 20
      zoom_out:
      - 0.95
      - 0.9
      - 0.8
      zoom_in:
      - 1.05
      - 1.1
      - 1.2
      brightness:
      - 0.9
      - 0.75
      - 0.6
      gamma:
      - 1.25
      - 1.5
      - 2.0
      blur:
      - 1.0
      - 2.0
      - 3.0
      jpeg:
      - 90
      - 60
      - 30
      noise:
      - 4
      - 8
      - 16
      shadow_hard:
      - 0.2
      - 0.4
      - 0.6
      shadow_soft:
      - 0.2
      - 0.4
      - 0.6
      gradient:
      - 0.2
      - 0.4
      - 0.6
      specular:
      - 0.3
      - 0.6
      - 1.0
      colour_temp:
      - 0.05
      - 0.1
      - 0.2
    goal:
      padding_kinds:
      - pad_replicate
      - pad_flat
      padding_min: 0.95
      middle_min: 0.93
      clean_min: 0.98
      lighting_kinds:
      - shadow_hard
      - shadow_soft
      - gradient
      - specular
      - colour_temp
      lighting_strongest_min: 0.85
report:
  title: 'Finding a Needle in a Haystack: the paper''s numbers beside ours'
  paper:
    segmentation:
      max_f1:
        proposed: 0.9
        grabcut: 0.84
        snake: 0.71
    grasping:
      success_rate:
        rg: 0.92
        olg: 0.64
      false_alarm_rate:
        rg: 0.13
        olg: 0.063
      p_value: 0.029
      picks_per_instrument: 10
      rg_false_alarms: 6
      rg_successes: 46
      scalpel_false_alarm_share: 0.62
    recognition:
      best:
        feature: roi_hog
        classifier: rbf_svm
        accuracy: 0.948
tracking:
  enabled: true
  uri: sqlite:///mlflow.db
  experiment: rsn
  unreachable: fail
profile:
  name: full
seed: 20170101
jobs: 2
executor:
  backend: loky
  address: local

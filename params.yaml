paths:
  data: data
  reports: reports
  manifest: manifest/surgical-instrument-dataset.sha256
  dataset_mirror: ../shared/datasets/Surgical-Instrument-Dataset-master.zip
  raw: data/raw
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
  claims: reports/claims.json
  headline: reports/headline.json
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
  claims_rule: A level is reproduced when the paper's number lies inside our 95% interval
    and the interval is no wider than the claim's tolerance, or when the whole interval
    is on the better side; not reproduced when the whole interval is on the worse
    side; inconclusive when the interval holds the paper's number but is too wide
    (with the samples that would decide it). An ordering is reproduced when a paired
    test on the same folds, originals or trials is significant (one-sided, 5%) in
    the paper's direction, not reproduced when the interval of the difference excludes
    every difference of at least the claim's margin, inconclusive otherwise. A mechanism
    is reproduced when every measurement that shows it passes its check.
  claims:
  - id: segmentation_level
    headline: seg_max_f1
    claim: The proposed segmentation reaches max F1 0.90
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: level
    paper: 0.9
    metrics: reports/segmentation/metrics.json
    ours: grouped.proposed.max_f1
    interval: grouped.proposed.max_f1_ci
    'n': frames.compared
    better: higher
    tolerance: 0.03
    test: bootstrap over originals (rotations kept together), 95%
  - id: segmentation_beats_grabcut
    claim: The proposed segmentation outperforms grabCut in max F1 (0.90 against 0.84)
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper:
    - 0.9
    - 0.84
    metrics: reports/segmentation/metrics.json
    ours: grouped.paired.proposed-grabcut.max_f1
    interval: grouped.paired.proposed-grabcut.max_f1_ci
    p: grouped.paired.proposed-grabcut.max_f1_p
    'n': frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: segmentation_beats_snake
    claim: The proposed segmentation outperforms the snake in max F1 (0.90 against
      0.71)
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper:
    - 0.9
    - 0.71
    metrics: reports/segmentation/metrics.json
    ours: grouped.paired.proposed-snake.max_f1
    interval: grouped.paired.proposed-snake.max_f1_ci
    p: grouped.paired.proposed-snake.max_f1_p
    'n': frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: segmentation_best_auc
    claim: The proposed segmentation has a higher AUC than grabCut
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper: highest AUC and max F1, followed by grabCut and last snake
    metrics: reports/segmentation/metrics.json
    ours: grouped.paired.proposed-grabcut.auc
    interval: grouped.paired.proposed-grabcut.auc_ci
    p: grouped.paired.proposed-grabcut.auc_p
    'n': frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: grabcut_beats_snake
    claim: grabCut outperforms the snake in max F1 (0.84 against 0.71)
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper:
    - 0.84
    - 0.71
    metrics: reports/segmentation/metrics.json
    ours: grouped.paired.grabcut-snake.max_f1
    interval: grouped.paired.grabcut-snake.max_f1_ci
    p: grouped.paired.grabcut-snake.max_f1_p
    'n': frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: grabcut_level
    headline: grabcut_max_f1
    claim: grabCut reaches max F1 0.84
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: level
    paper: 0.84
    metrics: reports/segmentation/metrics.json
    ours: grouped.grabcut.max_f1
    interval: grouped.grabcut.max_f1_ci
    'n': frames.compared
    better: none
    tolerance: 0.03
    test: bootstrap over originals, 95%
  - id: snake_level
    claim: The snake reaches max F1 0.71
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: level
    paper: 0.71
    metrics: reports/segmentation/metrics.json
    ours: grouped.snake.max_f1
    interval: grouped.snake.max_f1_ci
    'n': frames.compared
    better: none
    tolerance: 0.03
    test: bootstrap over originals, 95%
  - id: rg_success_level
    headline: rg_success
    claim: Reactive grasping picks with success rate 0.92
    section: Reactive Grasping Experiment (Figure 13)
    kind: level
    paper: 0.92
    metrics: reports/grasp/metrics.json
    ours: powered.success.rg.rate
    interval: powered.success.rg.ci
    'n': powered.n_per_protocol
    better: higher
    tolerance: 0.05
    test: Wilson 95% interval over the powered study's scenes
    diagnosis:
      text: of {n} scenes RG lost {weak} to a weak hold, {lift} in the lift, {transfer}
        in the transfer and {none} without contact; its face meets standing piles
        at a median {standing:.1f} deg at switch-on (flat piles {flat:.1f} deg)
      values:
        'n': powered.n_per_protocol
        weak: powered.failures.rg.weak_hold
        lift: powered.failures.rg.lost_in_lift
        transfer: powered.failures.rg.lost_in_transfer
        none: powered.failures.rg.no_contact
        standing: powered.misalignment_deg.rg.per_pose.standing.median
        flat: powered.misalignment_deg.rg.per_pose.flat.median
  - id: olg_success_level
    headline: olg_success
    claim: Open-loop grasping picks with success rate 0.64
    section: Reactive Grasping Experiment (Figure 13)
    kind: level
    paper: 0.64
    metrics: reports/grasp/metrics.json
    ours: powered.success.olg.rate
    interval: powered.success.olg.ci
    'n': powered.n_per_protocol
    better: none
    tolerance: 0.05
    test: Wilson 95% interval over the powered study's scenes
    diagnosis:
      text: the rig's optical approach errs by a median {flat:.1f} deg on flat piles
        (p90 {flat90:.0f} deg) and {standing:.1f} deg on standing ones, and the dose-response
        curve brings OLG down to the paper's 0.64 only with {added:.1f} deg [{low:.1f},
        {high:.1f}] of orientation error added to that approach (the rig's own error
        is the curve's 0 level, where OLG picks {at_zero:.2f})
      values:
        flat: normal_error_deg.flat.optical.median
        flat90: normal_error_deg.flat.optical.p90
        standing: normal_error_deg.standing.optical.median
        added: dose_response.olg_error_at_paper_rate
        low: dose_response.olg_error_at_paper_rate_ci.0
        high: dose_response.olg_error_at_paper_rate_ci.1
        at_zero: dose_response.olg.fitted.0
  - id: rg_beats_olg
    claim: RG beats OLG in pick success (0.92 against 0.64, paired t-test p = 0.029)
    section: Reactive Grasping Experiment (Figure 13)
    kind: ordering
    paper:
    - 0.92
    - 0.64
    metrics: reports/grasp/metrics.json
    ours: powered.success.rg_minus_olg
    interval: powered.success.rg_minus_olg_ci
    p: powered.mcnemar_p
    'n': powered.n_per_protocol
    margin: 0.05
    test: exact McNemar on the paired scenes, one-sided
    diagnosis:
      text: RG's face meets the target at a median {rg:.1f} deg at switch-on against
        OLG's {olg:.1f} deg (flat piles {rg_flat:.1f} / {olg_flat:.1f} deg), yet on
        the paired scenes RG succeeds only {difference:+.3f} more often
      values:
        rg: powered.misalignment_deg.rg.median
        olg: powered.misalignment_deg.olg.median
        rg_flat: powered.misalignment_deg.rg.per_pose.flat.median
        olg_flat: powered.misalignment_deg.olg.per_pose.flat.median
        difference: powered.success.rg_minus_olg
  - id: rg_beats_olg_paper_protocol
    claim: 'On the paper''s protocol (10 picks per type), RG beats OLG: per-type paired
      one-tailed t-test p = 0.029'
    section: Reactive Grasping Experiment (Figure 13)
    kind: ordering
    paper:
    - 0.92
    - 0.64
    metrics: reports/grasp/metrics.json
    ours: rg_minus_olg
    interval: rg_minus_olg_ci
    p: p_value
    'n': rg.trials
    margin: 0.05
    test: the paper's per-type paired one-tailed t-test (interval Newcombe's, paired
      scenes)
    diagnosis:
      text: '{n} picks per protocol decide only a large gap: Newcombe''s interval
        on RG - OLG is [{low:+.3f}, {high:+.3f}] (on the powered study''s paired scenes:
        {powered:+.3f})'
      values:
        'n': rg.trials
        low: rg_minus_olg_ci.low
        high: rg_minus_olg_ci.high
        powered: powered.success.rg_minus_olg
  - id: rg_more_false_alarms
    claim: RG has the higher false-alarm rate (13% against 6.3%)
    section: Reactive Grasping Experiment
    kind: ordering
    paper:
    - 0.13
    - 0.063
    metrics: reports/grasp/metrics.json
    ours: powered.false_alarms.rg_minus_olg
    interval: powered.false_alarms.rg_minus_olg_ci
    p: powered.false_alarms.mcnemar_p
    'n': powered.n_per_protocol
    margin: 0.03
    test: exact McNemar on the paired scenes' false alarms per trial, one-sided
    diagnosis:
      text: 'a false alarm is a neighbour drawn along by the held part''s flux, which
        both protocols meet alike: per trial RG {rg:.3f}, OLG {olg:.3f} ({total} false
        alarms in all)'
      values:
        rg: powered.false_alarms.rg.per_trial
        olg: powered.false_alarms.olg.per_trial
        total: powered.false_alarms.total
  - id: rg_false_alarm_level
    headline: rg_false_alarms
    claim: 6 of RG's 46 successful picks lift several instruments (13%)
    section: Reactive Grasping Experiment
    kind: level
    paper: 0.13
    metrics: reports/grasp/metrics.json
    ours: powered.false_alarms.rg.per_success
    interval: powered.false_alarms.rg.per_success_ci
    'n': powered.success.rg.count
    better: none
    tolerance: 0.05
    test: Wilson 95% interval over the successful picks
    diagnosis:
      text: 'RG''s double picks are neighbours drawn along by the held part''s flux,
        a pull the rig assumes (grasp.rig.magnet.propagation_force: no datasheet gives
        one); {scalpel} of its {count} come with the scalpel, the lightest part, which
        lifts a neighbour on {scalpel_rate:.2f} of its successes against {hemostat_rate:.2f}
        for the hemostat'
      values:
        count: powered.false_alarms.rg.count
        scalpel: powered_protocols.rg.per_instrument.scalpel.false_alarms
        scalpel_rate: powered_protocols.rg.per_instrument.scalpel.false_alarm_rate
        hemostat_rate: powered_protocols.rg.per_instrument.hemostat.false_alarm_rate
  - id: scalpel_false_alarms
    claim: 62% of all false alarms occur when picking the scalpel
    section: Reactive Grasping Experiment
    kind: level
    paper: 0.62
    metrics: reports/grasp/metrics.json
    ours: powered.false_alarms.scalpel_share
    interval: powered.false_alarms.scalpel_share_ci
    'n': powered.false_alarms.total
    better: none
    tolerance: 0.1
    test: Wilson 95% interval over all false alarms
  - id: correction_improves_contact
    claim: Orientation correction leads to better contact between the magnet and the
      instruments
    section: Reactive Grasping Experiment
    kind: mechanism
    metrics: reports/grasp/metrics.json
    checks:
    - label: RG median misalignment at switch-on, powered study (deg)
      key: powered.misalignment_deg.rg.median
      op: <
      than: powered.misalignment_deg.olg.median
    test: face-to-surface misalignment at switch-on, per protocol, on the powered
      study's paired scenes
  - id: forces_measure_orientation
    claim: The four force sensors give the contact orientation (the premise of the
      reactive loop)
    section: Reactive Grasping Protocol
    kind: mechanism
    metrics: reports/grasp/metrics.json
    checks:
    - label: median tilt error (deg)
      key: sensing.tilt_error_median_deg
      op: <=
      value: 2.0
    - label: tilt correlation
      key: sensing.tilt_correlation
      op: '>='
      value: 0.95
    test: sensing bench, steel plate at known tilts 0-20 deg in 8 azimuths
    diagnosis:
      text: 'a narrow shank tilted about its own long axis touches the disc within
        a few millimetres of its centre and tilts it little: the Babcock''s estimates
        correlate r = {babcock:.2f} with its tilt, the plate''s r = {plate:.3f} (median
        error {plate_error:.2f} deg)'
      values:
        babcock:
          metrics: reports/grasp/details.json
          key: sensing_per_surface.babcock.tilt_correlation
        plate:
          metrics: reports/grasp/details.json
          key: sensing_per_surface.plate.tilt_correlation
        plate_error:
          metrics: reports/grasp/details.json
          key: sensing_per_surface.plate.tilt_error_median_deg
  - id: recognition_level
    headline: rec_accuracy
    claim: ROI-HOG with an RBF SVM recognises the instruments with accuracy 0.948
    section: Instrument Recognition Experiment (Figure 14)
    kind: level
    paper: 0.948
    metrics: reports/recognition/metrics.json
    ours: accuracy.roi_hog.rbf_svm.mean
    interval: accuracy.roi_hog.rbf_svm.ci
    'n': cv.groups
    better: higher
    tolerance: 0.02
    test: bootstrap over groups of originals, 95%
  - id: roi_hog_beats_efd
    claim: ROI-HOG outperforms EFD (RBF SVM)
    section: Instrument Recognition Experiment (Figure 14)
    kind: ordering
    paper: ROI-HOG best of the benchmark features
    metrics: reports/recognition/metrics.json
    ours: paired.rbf_svm.roi_hog_minus_efd
    interval: paired.rbf_svm.roi_hog_minus_efd_ci
    p: paired.rbf_svm.roi_hog_minus_efd_p
    'n': cv.groups
    margin: 0.01
    test: paired bootstrap over groups, one-sided
  - id: roi_hog_beats_hog
    claim: ROI-HOG outperforms whole-image HOG (RBF SVM)
    section: Instrument Recognition Experiment (Figure 14)
    kind: ordering
    paper: ROI-HOG best of the benchmark features
    metrics: reports/recognition/metrics.json
    ours: paired.rbf_svm.roi_hog_minus_hog
    interval: paired.rbf_svm.roi_hog_minus_hog_ci
    p: paired.rbf_svm.roi_hog_minus_hog_p
    'n': cv.groups
    margin: 0.01
    test: paired bootstrap over groups, one-sided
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
  experiments:
  - name: Instrument pack segmentation (Figure 11, grouped 10-fold CV; every method
      on the same 60 frames, one rotation per original, unless marked all 480)
    metrics: reports/segmentation/metrics.json
    config: segmentation
    rows:
    - label: 'proposed: max F1'
      paper: 0.9
      key: grouped.proposed.max_f1
    - label: 'proposed: max F1, 95% interval low'
      paper: null
      key: grouped.proposed.max_f1_ci.low
    - label: 'proposed: max F1, 95% interval high'
      paper: null
      key: grouped.proposed.max_f1_ci.high
    - label: 'grabCut (full resolution, iterations by training folds): max F1'
      paper: 0.84
      key: grouped.grabcut.max_f1
    - label: 'grabCut: max F1, 95% interval low'
      paper: null
      key: grouped.grabcut.max_f1_ci.low
    - label: 'grabCut: max F1, 95% interval high'
      paper: null
      key: grouped.grabcut.max_f1_ci.high
    - label: 'snake (kind by training folds): max F1'
      paper: 0.71
      key: grouped.snake.max_f1
    - label: 'snake: max F1, 95% interval low'
      paper: null
      key: grouped.snake.max_f1_ci.low
    - label: 'snake: max F1, 95% interval high'
      paper: null
      key: grouped.snake.max_f1_ci.high
    - label: 'proposed - grabCut: max F1 (paired)'
      paper: null
      key: grouped.paired.proposed-grabcut.max_f1
    - label: 'proposed - snake: max F1 (paired)'
      paper: null
      key: grouped.paired.proposed-snake.max_f1
    - label: 'proposed: AUC'
      paper: null
      key: grouped.proposed.auc
    - label: 'grabCut: AUC'
      paper: null
      key: grouped.grabcut.auc
    - label: 'snake: AUC'
      paper: null
      key: grouped.snake.auc
    - label: 'proposed: max F1, all 480 frames'
      paper: 0.9
      key: grouped.proposed_all_frames.max_f1
    - label: 'variant proposed+ (smoothed ratio, by inner CV): max F1, all 480 frames'
      paper: null
      key: grouped.proposed_plus_all_frames.max_f1
    - label: 'proposed+: max F1, all 480 frames, 95% interval low'
      paper: null
      key: grouped.proposed_plus_all_frames.max_f1_ci.low
    - label: 'proposed+: max F1, all 480 frames, 95% interval high'
      paper: null
      key: grouped.proposed_plus_all_frames.max_f1_ci.high
    - label: 'proposed+ - proposed: max F1, all 480 frames (paired)'
      paper: null
      key: grouped.paired.proposed_plus_all_frames-proposed_all_frames.max_f1
    - label: mayo mask IoU vs the authors' masks
      paper: null
      key: mayo_iou
  - name: Reactive vs open-loop grasping (Figure 13; the paper's protocol, 10 picks
      per type and protocol, and a powered study of paired scenes; Wilson 95% intervals
      on rates, Newcombe's on paired differences) and the sensing bench
    metrics: reports/grasp/metrics.json
    config: grasp
    rows:
    - label: 'paper protocol: RG pick success rate'
      paper: 0.92
      key: rg.success_rate
    - label: 'paper protocol: RG pick success, 95% interval low'
      paper: null
      key: rg.success_ci.low
    - label: 'paper protocol: RG pick success, 95% interval high'
      paper: null
      key: rg.success_ci.high
    - label: 'paper protocol: OLG pick success rate'
      paper: 0.64
      key: olg.success_rate
    - label: 'paper protocol: OLG pick success, 95% interval low'
      paper: null
      key: olg.success_ci.low
    - label: 'paper protocol: OLG pick success, 95% interval high'
      paper: null
      key: olg.success_ci.high
    - label: 'paper protocol: RG false alarms per successful pick'
      paper: 0.13
      key: rg.false_alarm_rate
    - label: 'paper protocol: RG false alarms per success, 95% interval high'
      paper: null
      key: rg.false_alarm_ci.high
    - label: 'paper protocol: OLG false alarms per successful pick'
      paper: 0.063
      key: olg.false_alarm_rate
    - label: 'paper protocol: OLG false alarms per success, 95% interval high'
      paper: null
      key: olg.false_alarm_ci.high
    - label: 'paper protocol: RG false alarms per trial'
      paper: null
      key: rg.false_alarms_per_trial
    - label: 'paper protocol: OLG false alarms per trial'
      paper: null
      key: olg.false_alarms_per_trial
    - label: 'paper protocol: paired one-tailed t-test p (per-type success rates)'
      paper: 0.029
      key: p_value
    - label: 'paper protocol: RG - OLG success (paired scenes)'
      paper: null
      key: rg_minus_olg
    - label: 'paper protocol: exact McNemar p, one-sided (paired scenes)'
      paper: null
      key: mcnemar_p
    - label: 'paper protocol: share of false alarms on the scalpel'
      paper: 0.62
      key: false_alarm_share.share
    - label: 'paper protocol: RG median misalignment at switch-on (deg)'
      paper: null
      key: rg.misalignment_deg.median
    - label: 'paper protocol: OLG median misalignment at switch-on (deg)'
      paper: null
      key: olg.misalignment_deg.median
    - label: 'powered: scenes per protocol'
      paper: null
      key: powered.n_per_protocol
    - label: 'powered: RG pick success rate'
      paper: 0.92
      key: powered.success.rg.rate
    - label: 'powered: RG pick success, 95% interval low'
      paper: null
      key: powered.success.rg.ci.low
    - label: 'powered: RG pick success, 95% interval high'
      paper: null
      key: powered.success.rg.ci.high
    - label: 'powered: OLG pick success rate'
      paper: 0.64
      key: powered.success.olg.rate
    - label: 'powered: OLG pick success, 95% interval low'
      paper: null
      key: powered.success.olg.ci.low
    - label: 'powered: OLG pick success, 95% interval high'
      paper: null
      key: powered.success.olg.ci.high
    - label: 'powered: RG - OLG success'
      paper: null
      key: powered.success.rg_minus_olg
    - label: 'powered: RG - OLG success, 95% interval low'
      paper: null
      key: powered.success.rg_minus_olg_ci.low
    - label: 'powered: RG - OLG success, 95% interval high'
      paper: null
      key: powered.success.rg_minus_olg_ci.high
    - label: 'powered: exact McNemar p, one-sided, RG better'
      paper: 0.029
      key: powered.mcnemar_p
    - label: 'powered: paired one-tailed t-test p (per-type success rates)'
      paper: 0.029
      key: powered.t_test_p
    - label: 'powered: RG - OLG success: range over scene batches'
      paper: null
      key: powered.batch_spread.rg_minus_olg_range
    - label: 'powered: RG false alarms per successful pick'
      paper: 0.13
      key: powered.false_alarms.rg.per_success
    - label: 'powered: RG false alarms per success, 95% interval low'
      paper: null
      key: powered.false_alarms.rg.per_success_ci.low
    - label: 'powered: RG false alarms per success, 95% interval high'
      paper: null
      key: powered.false_alarms.rg.per_success_ci.high
    - label: 'powered: OLG false alarms per successful pick'
      paper: 0.063
      key: powered.false_alarms.olg.per_success
    - label: 'powered: OLG false alarms per success, 95% interval high'
      paper: null
      key: powered.false_alarms.olg.per_success_ci.high
    - label: 'powered: RG - OLG false alarms per trial'
      paper: null
      key: powered.false_alarms.rg_minus_olg
    - label: 'powered: share of false alarms on the scalpel'
      paper: 0.62
      key: powered.false_alarms.scalpel_share
    - label: 'powered: RG misalignment at switch-on, median (deg)'
      paper: null
      key: powered.misalignment_deg.rg.median
    - label: 'powered: RG misalignment at switch-on, p90 (deg)'
      paper: null
      key: powered.misalignment_deg.rg.p90
    - label: 'powered: OLG misalignment at switch-on, median (deg)'
      paper: null
      key: powered.misalignment_deg.olg.median
    - label: 'powered: OLG misalignment at switch-on, p90 (deg)'
      paper: null
      key: powered.misalignment_deg.olg.p90
    - label: 'beyond the paper, powered: ARG (adaptive current) pick success rate'
      paper: null
      key: powered_arg.success.arg.rate
    - label: 'powered: ARG pick success, 95% interval low'
      paper: null
      key: powered_arg.success.arg.ci.low
    - label: 'powered: ARG pick success, 95% interval high'
      paper: null
      key: powered_arg.success.arg.ci.high
    - label: 'powered: RG - ARG success (paired)'
      paper: null
      key: powered_arg.success.rg_minus_arg
    - label: 'powered: exact McNemar p, one-sided, RG succeeds more than ARG'
      paper: null
      key: powered_arg.mcnemar_p
    - label: 'powered: ARG false alarms per trial'
      paper: null
      key: powered_arg.false_alarms.arg.per_trial
    - label: 'powered: ARG false alarms per trial, 95% interval high'
      paper: null
      key: powered_arg.false_alarms.arg.per_trial_ci.high
    - label: 'powered: RG false alarms per trial'
      paper: null
      key: powered_arg.false_alarms.rg.per_trial
    - label: 'powered: OLG false alarms per trial'
      paper: null
      key: powered.false_alarms.olg.per_trial
    - label: 'powered: exact McNemar p, one-sided, RG lifts several more often than
        ARG'
      paper: null
      key: powered_arg.false_alarms.mcnemar_p
    - label: 'powered: time per pick, OLG (simulated s)'
      paper: null
      key: powered_protocols.olg.time_per_pick_s.mean
    - label: 'powered: time per pick, RG (simulated s)'
      paper: null
      key: powered_protocols.rg.time_per_pick_s.mean
    - label: 'powered: time per pick, ARG (simulated s)'
      paper: null
      key: powered_protocols.arg.time_per_pick_s.mean
    - label: 'powered: optical normal error, flat piles, median (deg)'
      paper: null
      key: normal_error_deg.flat.optical.median
    - label: 'powered: optical normal error, flat piles, p90 (deg)'
      paper: null
      key: normal_error_deg.flat.optical.p90
    - label: 'powered: optical normal error, standing piles, median (deg)'
      paper: null
      key: normal_error_deg.standing.optical.median
    - label: 'powered: optical normal error, standing piles, p90 (deg)'
      paper: null
      key: normal_error_deg.standing.optical.p90
    - label: 'powered: approach error with the hand-eye error, flat piles, median
        (deg)'
      paper: null
      key: normal_error_deg.flat.approach.median
    - label: 'dose-response: added error at which OLG''s fitted curve falls to the
        paper''s 0.64 (deg)'
      paper: null
      key: dose_response.olg_error_at_paper_rate
    - label: 'dose-response: that error, 95% interval low'
      paper: null
      key: dose_response.olg_error_at_paper_rate_ci.low
    - label: 'dose-response: that error, 95% interval high'
      paper: null
      key: dose_response.olg_error_at_paper_rate_ci.high
    - label: 'dose-response: OLG logistic slope (per deg)'
      paper: null
      key: dose_response.olg.slope
    - label: 'dose-response: RG logistic slope (per deg)'
      paper: null
      key: dose_response.rg.slope
    - label: 'sensing bench: median tilt error, tilts up to 20 deg (deg)'
      paper: null
      key: sensing.tilt_error_median_deg
    - label: 'sensing bench: p90 tilt error, tilts up to 20 deg (deg)'
      paper: null
      key: sensing.tilt_error_p90_deg
    - label: 'sensing bench: correlation of estimated and true tilt'
      paper: null
      key: sensing.tilt_correlation
  - name: The rig's depth camera against the dataset's Kinect images (grasp_depth_model;
      statistics of the held-out half of the 60 originals, the camera fitted on the
      other half; levels are 8-bit depth levels, about a millimetre)
    metrics: reports/grasp/depth_model.json
    config: grasp.depth_model
    rows:
    - label: 'dataset: tray patch noise, 8 x 8 plane residual (levels)'
      paper: null
      key: real.patch_noise.mean
    - label: 'kinect camera: tray patch noise (levels)'
      paper: null
      key: synthetic.kinect.patch_noise
    - label: 'ideal camera: tray patch noise (levels)'
      paper: null
      key: synthetic.ideal.patch_noise
    - label: 'dataset: noise autocorrelation at 2 px'
      paper: null
      key: real.autocorrelation_2.mean
    - label: 'kinect camera: noise autocorrelation at 2 px'
      paper: null
      key: synthetic.kinect.autocorrelation_2
    - label: 'ideal camera: noise autocorrelation at 2 px'
      paper: null
      key: synthetic.ideal.autocorrelation_2
    - label: 'dataset: 10-90% depth edge rise across pile boundaries (px)'
      paper: null
      key: real.edge_rise_depth.mean
    - label: 'dataset: the same across the colour edge (px)'
      paper: null
      key: real.edge_rise_colour.mean
    - label: 'kinect camera: depth edge rise (px)'
      paper: null
      key: synthetic.kinect.edge_rise_depth
    - label: 'ideal camera: depth edge rise (px)'
      paper: null
      key: synthetic.ideal.edge_rise_depth
    - label: 'dataset: isolated steel''s standout above the tray (levels)'
      paper: null
      key: real.standout_isolated.mean
    - label: 'kinect camera: isolated steel''s standout (levels)'
      paper: null
      key: synthetic.kinect.standout_isolated
    - label: 'ideal camera: isolated steel''s standout (levels)'
      paper: null
      key: synthetic.ideal.standout_isolated
    - label: 'KS test of the tray patch noise, p: kinect camera'
      paper: null
      key: ks_p.kinect
    - label: 'KS test of the tray patch noise, p: ideal camera'
      paper: null
      key: ks_p.ideal
  - name: 'Instrument recognition (Figure 14, grouped 5-fold CV; caveat: each class
      is ONE physical instrument, so this tests new poses of the same 5 instruments,
      not new instruments)'
    metrics: reports/recognition/metrics.json
    config: recognition
    rows:
    - label: ROI-HOG + RBF SVM accuracy
      paper: 0.948
      key: accuracy.roi_hog.rbf_svm.mean
      spread: accuracy.roi_hog.rbf_svm.std
    - label: 'ROI-HOG + RBF SVM: 95% interval low (group bootstrap)'
      paper: null
      key: accuracy.roi_hog.rbf_svm.ci.low
    - label: 'ROI-HOG + RBF SVM: 95% interval high'
      paper: null
      key: accuracy.roi_hog.rbf_svm.ci.high
    - label: ROI-HOG - EFD, RBF SVM (paired)
      paper: null
      key: paired.rbf_svm.roi_hog_minus_efd
    - label: ROI-HOG - HOG, RBF SVM (paired)
      paper: null
      key: paired.rbf_svm.roi_hog_minus_hog
    - label: ROI-HOG + linear SVM accuracy
      paper: null
      key: accuracy.roi_hog.linear_svm.mean
      spread: accuracy.roi_hog.linear_svm.std
    - label: HOG + RBF SVM accuracy
      paper: null
      key: accuracy.hog.rbf_svm.mean
      spread: accuracy.hog.rbf_svm.std
    - label: EFD + RBF SVM accuracy
      paper: null
      key: accuracy.efd.rbf_svm.mean
      spread: accuracy.efd.rbf_svm.std
    - label: 'ROI-HOG distance: two variants of one original (standardised)'
      paper: null
      key: instrument_distance.same_original
    - label: 'ROI-HOG distance: two originals of one class (= one instrument)'
      paper: null
      key: instrument_distance.same_class_other_original
    - label: 'ROI-HOG distance: two classes'
      paper: null
      key: instrument_distance.other_class
  - name: Recognition robustness (perturbed test folds; background method chosen on
      training folds)
    metrics: reports/recognition/robustness.json
    config: recognition
    rows:
    - label: clean accuracy (chosen method)
      paper: null
      key: chosen.clean.accuracy
    - label: worst padding cell accuracy (chosen)
      paper: null
      key: chosen.goal.padding_worst.accuracy
    - label: worst middle-strength cell accuracy (chosen)
      paper: null
      key: chosen.goal.middle_worst.accuracy
    - label: worst middle-strength lighting cell accuracy (chosen)
      paper: null
      key: chosen.goal.lighting_middle_worst.accuracy
    - label: worst strongest lighting cell accuracy (chosen)
      paper: null
      key: chosen.goal.lighting_strongest_worst.accuracy
    - label: clean accuracy, robust method (before the shadow-aware one)
      paper: null
      key: methods.robust.clean.accuracy
    - label: worst middle-strength lighting cell accuracy, robust (before)
      paper: null
      key: methods.robust.goal.lighting_middle_worst.accuracy
    - label: worst strongest lighting cell accuracy, robust (before)
      paper: null
      key: methods.robust.goal.lighting_strongest_worst.accuracy
  - name: 'Pose estimation on the dataset''s real piles: the flat/standing call (sigma_h
      > sigma_ref) against 60 hand-labelled piles (labels/README.md); Wilson 95% intervals'
    metrics: reports/grasp/pose.json
    config: grasp.camera
    rows:
    - label: labelled piles
      paper: null
      key: pose_real.n
    - label: labelled standing
      paper: null
      key: pose_real.standing
    - label: accuracy at this camera's sigma_ref
      paper: null
      key: pose_real.camera.accuracy
    - label: accuracy at this camera's sigma_ref, 95% interval low
      paper: null
      key: pose_real.camera.interval.low
    - label: accuracy at this camera's sigma_ref, 95% interval high
      paper: null
      key: pose_real.camera.interval.high
    - label: piles called standing at this camera's sigma_ref
      paper: null
      key: pose_real.camera.called_standing
    - label: accuracy at the ideal camera's sigma_ref
      paper: null
      key: pose_real.ideal.accuracy
    - label: accuracy at the ideal camera's sigma_ref, 95% interval low
      paper: null
      key: pose_real.ideal.interval.low
    - label: accuracy at the ideal camera's sigma_ref, 95% interval high
      paper: null
      key: pose_real.ideal.interval.high
    - label: 'sigma_h against the labels: area under the ROC curve (any threshold)'
      paper: null
      key: pose_real.auc
    - label: 'all 301 real piles: share called standing'
      paper: null
      key: called_standing_share
  - name: Data augmentation (our sets against the authors')
    metrics: reports/augment/segmentation.json
    config: augment
    rows:
    - label: segmentation samples
      paper: 480
      key: samples
    - label: colour PSNR vs image_rotated (dB, mean)
      paper: null
      key: vs_published.color_psnr_db.mean
    - label: label mean IoU vs image_rotated
      paper: null
      key: vs_published.label_mean_iou.mean
  - name: 'Clearing a whole tray (beyond the paper): the Figure 12 tray of 31 instruments
      picked until empty or 3 x 31 attempts, paired trays per protocol; 95% percentile-bootstrap
      intervals over trays. Double picks per clearing attempt are the tray''s false
      alarms per successful pick.'
    metrics: reports/grasp/tray.json
    config: grasp.tray
    rows:
    - label: 'tray, OLG: share of the tray cleared'
      paper: null
      key: olg.cleared_fraction
    - label: 'tray, OLG: share of the tray cleared, 95% interval low'
      paper: null
      key: olg.cleared_fraction_ci.low
    - label: 'tray, OLG: share of the tray cleared, 95% interval high'
      paper: null
      key: olg.cleared_fraction_ci.high
    - label: 'tray, OLG: attempts per instrument cleared'
      paper: null
      key: olg.attempts_per_instrument
    - label: 'tray, OLG: attempts per instrument cleared, 95% interval low'
      paper: null
      key: olg.attempts_per_instrument_ci.low
    - label: 'tray, OLG: attempts per instrument cleared, 95% interval high'
      paper: null
      key: olg.attempts_per_instrument_ci.high
    - label: 'tray, OLG: double picks per clearing attempt'
      paper: 0.063
      key: olg.double_pick_rate
    - label: 'tray, OLG: double picks per clearing attempt, 95% interval low'
      paper: null
      key: olg.double_pick_rate_ci.low
    - label: 'tray, OLG: double picks per clearing attempt, 95% interval high'
      paper: null
      key: olg.double_pick_rate_ci.high
    - label: 'tray, OLG: instruments dropped off the tray, per tray'
      paper: null
      key: olg.dropped_off_tray
    - label: 'tray, OLG: instruments dropped off the tray, per tray, 95% interval
        low'
      paper: null
      key: olg.dropped_off_tray_ci.low
    - label: 'tray, OLG: instruments dropped off the tray, per tray, 95% interval
        high'
      paper: null
      key: olg.dropped_off_tray_ci.high
    - label: 'tray, OLG: trays emptied within the budget'
      paper: null
      key: olg.trays_cleared
    - label: 'tray, OLG: simulated seconds per tray'
      paper: null
      key: olg.time_per_tray_s
    - label: 'tray, RG: share of the tray cleared'
      paper: null
      key: rg.cleared_fraction
    - label: 'tray, RG: share of the tray cleared, 95% interval low'
      paper: null
      key: rg.cleared_fraction_ci.low
    - label: 'tray, RG: share of the tray cleared, 95% interval high'
      paper: null
      key: rg.cleared_fraction_ci.high
    - label: 'tray, RG: attempts per instrument cleared'
      paper: null
      key: rg.attempts_per_instrument
    - label: 'tray, RG: attempts per instrument cleared, 95% interval low'
      paper: null
      key: rg.attempts_per_instrument_ci.low
    - label: 'tray, RG: attempts per instrument cleared, 95% interval high'
      paper: null
      key: rg.attempts_per_instrument_ci.high
    - label: 'tray, RG: double picks per clearing attempt'
      paper: 0.13
      key: rg.double_pick_rate
    - label: 'tray, RG: double picks per clearing attempt, 95% interval low'
      paper: null
      key: rg.double_pick_rate_ci.low
    - label: 'tray, RG: double picks per clearing attempt, 95% interval high'
      paper: null
      key: rg.double_pick_rate_ci.high
    - label: 'tray, RG: instruments dropped off the tray, per tray'
      paper: null
      key: rg.dropped_off_tray
    - label: 'tray, RG: instruments dropped off the tray, per tray, 95% interval low'
      paper: null
      key: rg.dropped_off_tray_ci.low
    - label: 'tray, RG: instruments dropped off the tray, per tray, 95% interval high'
      paper: null
      key: rg.dropped_off_tray_ci.high
    - label: 'tray, RG: trays emptied within the budget'
      paper: null
      key: rg.trays_cleared
    - label: 'tray, RG: simulated seconds per tray'
      paper: null
      key: rg.time_per_tray_s
    - label: 'tray, ARG: share of the tray cleared'
      paper: null
      key: arg.cleared_fraction
    - label: 'tray, ARG: share of the tray cleared, 95% interval low'
      paper: null
      key: arg.cleared_fraction_ci.low
    - label: 'tray, ARG: share of the tray cleared, 95% interval high'
      paper: null
      key: arg.cleared_fraction_ci.high
    - label: 'tray, ARG: attempts per instrument cleared'
      paper: null
      key: arg.attempts_per_instrument
    - label: 'tray, ARG: attempts per instrument cleared, 95% interval low'
      paper: null
      key: arg.attempts_per_instrument_ci.low
    - label: 'tray, ARG: attempts per instrument cleared, 95% interval high'
      paper: null
      key: arg.attempts_per_instrument_ci.high
    - label: 'tray, ARG: double picks per clearing attempt'
      paper: null
      key: arg.double_pick_rate
    - label: 'tray, ARG: double picks per clearing attempt, 95% interval low'
      paper: null
      key: arg.double_pick_rate_ci.low
    - label: 'tray, ARG: double picks per clearing attempt, 95% interval high'
      paper: null
      key: arg.double_pick_rate_ci.high
    - label: 'tray, ARG: instruments dropped off the tray, per tray'
      paper: null
      key: arg.dropped_off_tray
    - label: 'tray, ARG: instruments dropped off the tray, per tray, 95% interval
        low'
      paper: null
      key: arg.dropped_off_tray_ci.low
    - label: 'tray, ARG: instruments dropped off the tray, per tray, 95% interval
        high'
      paper: null
      key: arg.dropped_off_tray_ci.high
    - label: 'tray, ARG: trays emptied within the budget'
      paper: null
      key: arg.trays_cleared
    - label: 'tray, ARG: simulated seconds per tray'
      paper: null
      key: arg.time_per_tray_s
  figures:
  - number: '4'
    title: Mayo segmentation
    caption: Raw depth image I_D, the Otsu foreground mask M_fg and the mayo mask
      M_mayo chosen by rectangularity.
    config: segmentation.mayo
    path: reports/segmentation/figures/figure4_mayo.png
  - number: '5'
    title: Codebook clusters
    caption: 'GMM codebook entries of the foreground and background classes: weight
      w_k and hue-saturation histogram hist_k of each, with the cluster''s average
      patch.'
    config: segmentation.codebook
    path: reports/segmentation/figures/figure5_codebooks.png
  - number: '6'
    title: Pose estimation
    caption: A pile's mask, colour and depth; Hough lines, the perpendicular scanning
      line through the centroid and the initial grasp point; the depth profile along
      that line and sigma_h against sigma_ref.
    config: grasp
    path: reports/grasp/figures/fig6_pose.png
  - number: '8'
    title: Force readings of one reactive pick
    caption: The four normalised sensor forces (eq. 6) of one reactive grasp in the
      rig, with its contact peaks.
    config: grasp
    path: reports/grasp/figures/fig8_trace.png
  - number: '10'
    title: Instrument recognition framework
    caption: Foreground from the background model, contour, major axis, upright rotation,
      handle-down flip and the ROI image R, for one example of each class.
    config: recognition
    path: reports/recognition/figures/figure10.png
  - number: '11'
    title: Precision-recall curves
    caption: The proposed weighted-backprojection segmentation, its smoothed variant
      (grouped split), grabCut and the snake on the same frames (one rotation per
      original); AUC and max F1 with their 95% bootstrap intervals over originals
      in the legend, stars at max F1.
    config: segmentation
    path: reports/segmentation/figures/figure11_pr.png
  - number: '13'
    title: Picking success rate
    caption: 'Per-instrument pick success with Wilson 95% intervals and false alarms
      per success, reactive grasping (RG) against open-loop grasping (OLG), in the
      pybullet rig: the paper''s protocol (10 picks per type) and the powered paired
      study.'
    config: grasp
    path: reports/grasp/figures/fig13_success.png
  - number: G1
    title: Sensing bench
    caption: The tilt the reactive loop reads from the four forces against the true
      face-to-surface tilt, on a steel plate at known tilts and azimuths and on the
      instruments; the shaded range lies beyond the headline (tilts up to 20 deg).
    config: grasp.analysis
    path: reports/grasp/figures/sensing_bench.png
  - number: G2
    title: Dose-response to orientation error
    caption: Pick success of RG and OLG against the orientation error added to the
      pose estimate, with Wilson 95% intervals (paired scenes per level), the fitted
      logistic curves, the paper's two rates (dotted) and the added error at which
      OLG's curve falls to the paper's 0.64 (dashed).
    config: grasp.analysis
    path: reports/grasp/figures/sensitivity.png
  - number: G3
    title: The depth camera
    caption: Two of the dataset's originals (colour and Kinect depth) beside a rig
      scene under the fitted kinect camera and the ideal one; depth contrast-stretched
      (2nd-98th percentile), nearer is brighter.
    config: grasp.depth_model
    path: reports/grasp/figures/depth_model.png
  - number: '14'
    title: Recognition accuracy
    caption: Accuracy of HOG, EFD and ROI-HOG features with five classifiers (grouped
      5-fold CV, mean and standard deviation), with the average and maximum over classifiers.
    config: recognition
    path: reports/recognition/figures/figure14.png
  - number: S1
    title: Example segmentations
    caption: Test-fold images segmented by the four methods at their pooled max-F1
      operating points (each baseline with its fold's chosen candidate), next to the
      ground truth.
    config: segmentation
    path: reports/segmentation/figures/examples.png
  - number: S2
    title: Confusion matrix of the best recognition model
    caption: Out-of-fold predictions of the best (feature, classifier) pair.
    config: recognition
    path: reports/recognition/figures/confusion.png
  - number: T1
    title: Clearing a tray
    caption: One tray as the rig camera sees it (height above the tray) before the
      first attempt, every few attempts and at the end, under each protocol from the
      same settled start.
    config: grasp.tray
    path: reports/grasp/figures/tray_snapshots.png
  - number: T2
    title: Instruments left against attempts
    caption: 'Instruments left on the tray after each attempt: the mean over trays
      per protocol, with the band from the 10th to the 90th percentile of trays.'
    config: grasp.tray
    path: reports/grasp/figures/tray_remaining.png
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

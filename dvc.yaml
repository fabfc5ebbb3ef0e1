# The pipeline. Paths come from params.yaml (`paths:`), so each is written once, in conf/paths.
# Each stage lists only the params it reads.
stages:
  # First: every other stage depends on its token, so a bad parameter stops `dvc repro` here,
  # before DVC removes any stage's outputs. It hashes the whole params.yaml (a misspelt key
  # anywhere reruns it) and conf/ (the schema's keys and types, and the report's tables, which
  # it loads: they are files of conf/ outside params.yaml).
  check_params:
    cmd: python stages/check_params.py --params params.yaml
    deps:
      - stages/check_params.py
      - src/rsn/pipeline/check_params.py
      - src/rsn/pipeline/schema.py
      - src/rsn/report/tables.py
      - conf
    params:
      - params.yaml:
    outs:
      # persist: a failing check leaves the last token, so that every output of the pipeline
      # is as it was; the token is the same for every valid configuration.
      - ${paths.params_check}:
          cache: false
          persist: true

  download:
    cmd: python stages/download.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/download.py
      - src/rsn/dataset/download.py
      - src/rsn/dataset/archive.py
      - src/rsn/dataset/manifest.py
      - ${paths.manifest}
    params:
      - dataset
    outs:
      # persist: DVC must not delete the verified dataset before the command runs; the stage
      # itself replaces it only with a new, verified copy (a failed download keeps the old one).
      - ${paths.raw}:
          persist: true
      # The readers' dep (see conf/paths). Cached, as the dataset it vouches for, so that a
      # queued experiment's checkout has both; persist, so that it stays with it.
      - ${paths.raw_verified}:
          persist: true

  augment_segmentation:
    cmd: python stages/augment_segmentation.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/augment_segmentation.py
      - src/rsn/augment/augment_segmentation.py
      - src/rsn/augment/labelme.py
      - src/rsn/augment/segmentation_set.py
      - src/rsn/imagestore.py
      - src/rsn/images.py
      - ${paths.raw_verified}
    params:
      - augment.segmentation
    outs:
      - ${paths.segmentation_set}
      - ${paths.augment_reports}/segmentation.json:
          cache: false

  augment_recognition:
    cmd: python stages/augment_recognition.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/augment_recognition.py
      - src/rsn/augment/alignment.py
      - src/rsn/augment/augment_recognition.py
      - src/rsn/augment/closeness.py
      - src/rsn/augment/duplicates.py
      - src/rsn/augment/panels.py
      - src/rsn/augment/pca_lighting.py
      - src/rsn/augment/recognition_set.py
      - src/rsn/augment/variants.py
      - src/rsn/figures.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/images.py
      - ${paths.raw_verified}
    params:
      - seed
      - augment.recognition
    outs:
      - ${paths.recognition_published}
      - ${paths.recognition_regenerated}
      - ${paths.augment_reports}/recognition:
          cache: false
      - ${paths.augment_reports}/recognition.json:
          cache: false

  segment_proposed:
    cmd: python stages/segment_proposed.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/segment_proposed.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/segmentation/backprojection.py
      - src/rsn/segmentation/codebook.py
      - src/rsn/segmentation/evaluation.py
      - src/rsn/segmentation/fold_codebooks.py
      - src/rsn/segmentation/fold_scores.py
      - src/rsn/segmentation/folds.py
      - src/rsn/segmentation/frame_statistics.py
      - src/rsn/segmentation/frames.py
      - src/rsn/segmentation/mayo.py
      - src/rsn/segmentation/patch_features.py
      - src/rsn/segmentation/patches.py
      - src/rsn/segmentation/segment_proposed.py
      - ${paths.segmentation_set}
    params:
      - seed
      - segmentation.folds
      - segmentation.mayo
      - segmentation.patches
      - segmentation.codebook
      - segmentation.baselines.frames_per_original
      - segmentation.bootstrap.thresholds
    outs:
      - ${paths.segmentation_proposed}
      - ${paths.segmentation_reports}/proposed.json:
          cache: false

  segment_proposed_plus:
    cmd: python stages/segment_proposed_plus.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/segment_proposed_plus.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/segmentation/backprojection.py
      - src/rsn/segmentation/codebook.py
      - src/rsn/segmentation/evaluation.py
      - src/rsn/segmentation/fold_codebooks.py
      - src/rsn/segmentation/folds.py
      - src/rsn/segmentation/frame_statistics.py
      - src/rsn/segmentation/frames.py
      - src/rsn/segmentation/level_evaluation.py
      - src/rsn/segmentation/level_maps.py
      - src/rsn/segmentation/mayo.py
      - src/rsn/segmentation/patch_features.py
      - src/rsn/segmentation/patches.py
      - src/rsn/segmentation/segment_proposed_plus.py
      - src/rsn/segmentation/variant_selection.py
      - ${paths.segmentation_set}
      - ${paths.segmentation_proposed}
    params:
      - seed
      - segmentation.folds
      - segmentation.mayo
      - segmentation.patches
      - segmentation.codebook
      - segmentation.baselines.frames_per_original
      - segmentation.proposed_plus
    outs:
      - ${paths.segmentation_proposed_plus}
      - ${paths.segmentation_reports}/proposed_plus.json:
          cache: false

  segment_grabcut:
    cmd: python stages/segment_grabcut.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/segment_grabcut.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/segmentation/baseline_frames.py
      - src/rsn/segmentation/baseline_selection.py
      - src/rsn/segmentation/baseline_study.py
      - src/rsn/segmentation/baselines.py
      - src/rsn/segmentation/evaluation.py
      - src/rsn/segmentation/folds.py
      - src/rsn/segmentation/frames.py
      - src/rsn/segmentation/mayo.py
      - src/rsn/segmentation/morphological_snakes.py
      - src/rsn/segmentation/segment_grabcut.py
      - ${paths.segmentation_set}
    params:
      - seed
      - segmentation.folds
      - segmentation.mayo
      - segmentation.baselines.frames_per_original
      - segmentation.baselines.examples
      - segmentation.baselines.grabcut
    outs:
      - ${paths.segmentation_grabcut}
      # Per-frame results keyed by frame and parameters: kept across runs (persist), so a
      # changed candidate recomputes only its own runs. In the DVC cache, so that a clone or an
      # experiment's temporary workspace (`dvc exp run --temp/--queue`) checks it out instead
      # of rerunning the stage (data/ is not in git).
      - ${paths.segmentation_cache}/grabcut:
          persist: true
      - ${paths.segmentation_reports}/grabcut.json:
          cache: false

  segment_snake:
    cmd: python stages/segment_snake.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/segment_snake.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/segmentation/baseline_frames.py
      - src/rsn/segmentation/baseline_selection.py
      - src/rsn/segmentation/baseline_study.py
      - src/rsn/segmentation/baselines.py
      - src/rsn/segmentation/evaluation.py
      - src/rsn/segmentation/folds.py
      - src/rsn/segmentation/frames.py
      - src/rsn/segmentation/mayo.py
      - src/rsn/segmentation/morphological_snakes.py
      - src/rsn/segmentation/segment_snake.py
      - ${paths.segmentation_set}
    params:
      - seed
      - segmentation.folds
      - segmentation.mayo
      - segmentation.baselines.frames_per_original
      - segmentation.baselines.examples
      - segmentation.baselines.snake
    outs:
      - ${paths.segmentation_snake}
      # Per-frame results keyed by frame and parameters: kept across runs (persist), so a
      # changed candidate recomputes only its own runs. In the DVC cache, so that a clone or an
      # experiment's temporary workspace (`dvc exp run --temp/--queue`) checks it out instead
      # of rerunning the stage (data/ is not in git).
      - ${paths.segmentation_cache}/snake:
          persist: true
      - ${paths.segmentation_reports}/snake.json:
          cache: false

  segment_report:
    cmd: python stages/segment_report.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/segment_report.py
      - src/rsn/figures.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/segmentation/backprojection.py
      - src/rsn/segmentation/baseline_selection.py
      - src/rsn/segmentation/bootstrap.py
      - src/rsn/segmentation/codebook.py
      - src/rsn/segmentation/evaluation.py
      - src/rsn/segmentation/figures.py
      - src/rsn/segmentation/folds.py
      - src/rsn/segmentation/frames.py
      - src/rsn/segmentation/level_maps.py
      - src/rsn/segmentation/mayo.py
      - src/rsn/segmentation/method_curves.py
      - src/rsn/segmentation/report_figures.py
      - src/rsn/segmentation/segment_report.py
      - src/rsn/stats.py
      - ${paths.segmentation_set}
      - ${paths.segmentation_proposed}
      - ${paths.segmentation_proposed_plus}
      - ${paths.segmentation_grabcut}
      - ${paths.segmentation_snake}
      - ${paths.segmentation_reports}/proposed.json
    params:
      - seed
      - segmentation
    outs:
      - ${paths.segmentation_reports}/metrics.json:
          cache: false
      - ${paths.segmentation_reports}/details.json:
          cache: false
      - ${paths.segmentation_reports}/pr:
          cache: false
      - ${paths.segmentation_reports}/figures:
          cache: false

  recognize_features:
    cmd: python stages/recognize_features.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/recognize_features.py
      - src/rsn/recognition/recognize_features.py
      - src/rsn/recognition/settings.py
      - src/rsn/recognition/chain.py
      - src/rsn/recognition/extract.py
      - src/rsn/recognition/background.py
      - src/rsn/recognition/pad_fit.py
      - src/rsn/recognition/roi.py
      - src/rsn/recognition/features.py
      - src/rsn/recognition/cache.py
      - src/rsn/recognition/figures.py
      - src/rsn/figures.py
      - src/rsn/imagestore.py
      - ${paths.recognition_regenerated}
      - ${paths.recognition_published}
    params:
      - augment.recognition.use
      - recognition.classes
      - recognition.background
      - recognition.roi
      - recognition.hog
      - recognition.efd
      - recognition.roi_hog
    outs:
      - ${paths.recognition}
      - ${paths.recognition_reports}/features.json:
          cache: false
      - ${paths.recognition_reports}/figures/figure10.png:
          cache: false

  recognize_evaluate:
    cmd: python stages/recognize_evaluate.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/recognize_evaluate.py
      - src/rsn/recognition/recognize_evaluate.py
      - src/rsn/recognition/evaluation.py
      - src/rsn/recognition/bootstrap.py
      - src/rsn/recognition/classifiers.py
      - src/rsn/recognition/cache.py
      - src/rsn/recognition/chain.py
      - src/rsn/recognition/figures.py
      - src/rsn/figures.py
      - src/rsn/seeding.py
      - src/rsn/stats.py
      - src/rsn/imagestore.py
      - src/rsn/recognition/background.py
      - src/rsn/recognition/extract.py
      - src/rsn/recognition/features.py
      - src/rsn/recognition/pad_fit.py
      - src/rsn/recognition/roi.py
      - src/rsn/recognition/settings.py
      - ${paths.recognition}
    params:
      - seed
      - recognition.classes
      - recognition.folds
      - recognition.classifiers
      - recognition.bootstrap
      - report.paper.recognition
    outs:
      - ${paths.recognition_reports}/metrics.json:
          cache: false
      - ${paths.recognition_reports}/confusion.csv:
          cache: false
      - ${paths.recognition_reports}/figures/figure14.png:
          cache: false
      - ${paths.recognition_reports}/figures/confusion.png:
          cache: false

  recognize_search:
    cmd: python stages/recognize_search.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/recognize_search.py
      - src/rsn/recognition/recognize_search.py
      - src/rsn/recognition/evaluation.py
      - src/rsn/recognition/classifiers.py
      - src/rsn/recognition/settings.py
      - src/rsn/recognition/chain.py
      - src/rsn/recognition/extract.py
      - src/rsn/recognition/features.py
      - src/rsn/recognition/cache.py
      - src/rsn/seeding.py
      - src/rsn/imagestore.py
      - src/rsn/recognition/background.py
      - src/rsn/recognition/pad_fit.py
      - src/rsn/recognition/roi.py
      - ${paths.recognition}
      - ${paths.recognition_regenerated}
      - ${paths.recognition_published}
    params:
      - seed
      - augment.recognition.use
      - recognition.folds
      - recognition.hog
      - recognition.efd
      - recognition.roi_hog
      - recognition.search
    outs:
      - ${paths.recognition_reports}/search.json:
          cache: false

  recognize_robustness:
    cmd: python stages/recognize_robustness.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/recognize_robustness.py
      - src/rsn/recognition/recognize_robustness.py
      - src/rsn/recognition/robustness.py
      - src/rsn/recognition/perturb.py
      - src/rsn/recognition/bootstrap.py
      - src/rsn/recognition/evaluation.py
      - src/rsn/recognition/classifiers.py
      - src/rsn/recognition/settings.py
      - src/rsn/recognition/chain.py
      - src/rsn/recognition/extract.py
      - src/rsn/recognition/background.py
      - src/rsn/recognition/pad_fit.py
      - src/rsn/recognition/roi.py
      - src/rsn/recognition/features.py
      - src/rsn/recognition/cache.py
      - src/rsn/recognition/figures.py
      - src/rsn/figures.py
      - src/rsn/seeding.py
      - src/rsn/stats.py
      - src/rsn/imagestore.py
      - ${paths.recognition}
      - ${paths.recognition_reports}/search.json
      - ${paths.recognition_regenerated}
      - ${paths.recognition_published}
    params:
      - seed
      - augment.recognition.use
      - recognition.folds
      - recognition.background
      - recognition.roi
      - recognition.hog
      - recognition.efd
      - recognition.roi_hog
      - recognition.bootstrap
      - recognition.robustness
    outs:
      - ${paths.recognition_reports}/robustness.json:
          cache: false
      - ${paths.recognition_reports}/figures/robustness.png:
          cache: false

  grasp_depth_model:
    cmd: python stages/grasp_depth_model.py --params params.yaml
    deps:
      - stages/grasp_depth_model.py
      - src/rsn/augment/labelme.py
      - src/rsn/augment/segmentation_set.py
      - src/rsn/figures.py
      - src/rsn/grasp/figures/depth.py
      - src/rsn/grasp/grasp_depth_model.py
      - src/rsn/grasp/perception/camera.py
      - src/rsn/grasp/perception/depth_model.py
      - src/rsn/grasp/perception/depth_statistics.py
      - src/rsn/grasp/perception/pose.py
      - src/rsn/grasp/sim/end_effector.py
      - src/rsn/grasp/sim/geometry.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/sim/magnet.py
      - src/rsn/grasp/sim/mount.py
      - src/rsn/grasp/sim/piles.py
      - src/rsn/grasp/sim/vec3.py
      - src/rsn/grasp/sim/world.py
      - src/rsn/images.py
      - src/rsn/seeding.py
      - src/rsn/stats.py
      - ${paths.params_check}
      - ${paths.raw_verified}
    params:
      - seed
      - grasp.depth_model
      - grasp.camera
      - grasp.rig
      - grasp.settle_s
      - grasp.standing_fraction
    outs:
      - ${paths.grasp_depth_model}:
          cache: false
      - ${paths.grasp_figures}/depth_model.png:
          cache: false

  grasp_calibrate_sigma:
    cmd: python stages/grasp_calibrate_sigma.py --params params.yaml
    deps:
      - stages/grasp_calibrate_sigma.py
      - src/rsn/grasp/grasp_calibrate_sigma.py
      - src/rsn/grasp/perception/camera.py
      - src/rsn/grasp/perception/depth_model.py
      - src/rsn/grasp/perception/pose.py
      - src/rsn/grasp/sim/end_effector.py
      - src/rsn/grasp/sim/geometry.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/sim/magnet.py
      - src/rsn/grasp/sim/mount.py
      - src/rsn/grasp/sim/piles.py
      - src/rsn/grasp/sim/vec3.py
      - src/rsn/grasp/sim/world.py
      - src/rsn/seeding.py
      - ${paths.params_check}
      - ${paths.grasp_depth_model}
    params:
      - seed
      - grasp.validation
      - grasp.settle_s
      - grasp.rig
      - grasp.camera
      - grasp.pose.hough
    outs:
      - ${paths.grasp_validation}
      - ${paths.grasp_sigma}:
          cache: false

  grasp_sensing_bench:
    cmd: python stages/grasp_sensing_bench.py --params params.yaml
    deps:
      - stages/grasp_sensing_bench.py
      - src/rsn/grasp/analysis/traces.py
      - src/rsn/grasp/control/forces.py
      - src/rsn/grasp/control/motions.py
      - src/rsn/grasp/control/sensor_calibration.py
      - src/rsn/grasp/grasp_sensing_bench.py
      - src/rsn/grasp/sim/end_effector.py
      - src/rsn/grasp/sim/geometry.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/sim/magnet.py
      - src/rsn/grasp/sim/mount.py
      - src/rsn/grasp/sim/piles.py
      - src/rsn/grasp/sim/vec3.py
      - src/rsn/grasp/sim/world.py
      - src/rsn/memo.py
      - src/rsn/seeding.py
      - ${paths.params_check}
    params:
      - seed
      - grasp.rig
      - grasp.calibration
      - grasp.control
      - grasp.bench
    outs:
      - ${paths.grasp_sensing_bench}
      # Per-unit results (rsn.memo), kept across runs (persist) so that a killed study resumes
      # where it stopped; a cache, never a result (the other outs are the same bytes without it).
      # In the DVC cache, like segment_grabcut's memo, so that a clone or a temporary experiment
      # workspace checks it out instead of rerunning the stage (data/ is not in git).
      - ${paths.grasp_memo_sensing_bench}:
          persist: true

  grasp_simulate:
    cmd: python stages/grasp_simulate.py --params params.yaml
    deps:
      - stages/grasp_simulate.py
      - src/rsn/grasp/analysis/outcomes.py
      - src/rsn/grasp/analysis/sigma_ref.py
      - src/rsn/grasp/analysis/traces.py
      - src/rsn/grasp/control/adaptive.py
      - src/rsn/grasp/control/forces.py
      - src/rsn/grasp/control/motions.py
      - src/rsn/grasp/control/protocols.py
      - src/rsn/grasp/control/sensor_calibration.py
      - src/rsn/grasp/grasp_simulate.py
      - src/rsn/grasp/perception/camera.py
      - src/rsn/grasp/perception/depth_model.py
      - src/rsn/grasp/perception/pose.py
      - src/rsn/grasp/sim/end_effector.py
      - src/rsn/grasp/sim/geometry.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/sim/magnet.py
      - src/rsn/grasp/sim/mount.py
      - src/rsn/grasp/sim/piles.py
      - src/rsn/grasp/sim/vec3.py
      - src/rsn/grasp/sim/world.py
      - src/rsn/grasp/studies/paired_scene.py
      - src/rsn/memo.py
      - src/rsn/seeding.py
      - ${paths.params_check}
      - ${paths.grasp_sigma}
      - ${paths.grasp_depth_model}
    params:
      - seed
      - grasp.trials_per_instrument
      - grasp.protocols
      - grasp.studies
      - grasp.standing_fraction
      - grasp.settle_s
      - grasp.dynamic_margin_mm
      - grasp.rig
      - grasp.calibration
      - grasp.camera
      - grasp.pose
      - grasp.noise
      - grasp.control
      - grasp.adaptive
    outs:
      - ${paths.grasp_traces}
      - ${paths.grasp_trials}
      - ${paths.grasp_simulation}:
          cache: false
      # Per-unit results (rsn.memo), kept across runs (persist) so that a killed study resumes
      # where it stopped; a cache, never a result (the other outs are the same bytes without it).
      # In the DVC cache, like segment_grabcut's memo, so that a clone or a temporary experiment
      # workspace checks it out instead of rerunning the stage (data/ is not in git).
      - ${paths.grasp_memo_simulate}:
          persist: true

  # A real robot's logs (grasp.source = logs), validated before grasp_analyse runs: a bad log
  # stops here and leaves the last good analysis in place (its outputs are cache: false).
  grasp_check_logs:
    cmd: python stages/grasp_check_logs.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/grasp_check_logs.py
      - src/rsn/grasp/grasp_check_logs.py
      - src/rsn/grasp/analysis/traces.py
      - ${grasp.logs}
    params:
      - grasp.source
      - grasp.logs
    outs:
      # persist: a bad log leaves the last summary (and grasp_analyse's outputs) in place.
      - ${paths.grasp_logs_check}:
          cache: false
          persist: true

  grasp_analyse:
    cmd: python stages/grasp_analyse.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/grasp_analyse.py
      - src/rsn/figures.py
      - src/rsn/grasp/grasp_analyse.py
      - src/rsn/grasp/analysis/comparison.py
      - src/rsn/grasp/analysis/contact_peaks.py
      - src/rsn/grasp/figures/grasping.py
      - src/rsn/grasp/analysis/outcomes.py
      - src/rsn/grasp/analysis/sensing_errors.py
      - src/rsn/stats.py
      - src/rsn/grasp/analysis/protocol_summary.py
      - src/rsn/grasp/analysis/traces.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/perception/pose.py
      - src/rsn/seeding.py
      - ${paths.grasp_logs_check}
      - ${paths.grasp_traces}
      - ${paths.grasp_trials}
      - ${paths.grasp_sigma}
      - ${paths.grasp_sensing_bench}
      # A real robot's force logs (grasp.source = logs): tracked, so new logs rerun the stage.
      - ${grasp.logs}
    params:
      - seed
      - grasp.source
      - grasp.logs
      - grasp.analysis
      - grasp.bench.goal_max_tilt_deg
      - grasp.rig.wrist_max_force
      - report.paper.grasping
    outs:
      - ${paths.grasp_metrics}:
          cache: false
      - ${paths.grasp_reports}/details.json:
          cache: false
      - ${paths.grasp_reports}/per_instrument.csv:
          cache: false
      - ${paths.grasp_figures}/fig8_trace.png:
          cache: false
      - ${paths.grasp_figures}/fig13_success.png:
          cache: false
      - ${paths.grasp_figures}/sensing_bench.png:
          cache: false
      - ${paths.grasp_figures}/sensitivity.png:
          cache: false

  grasp_tray:
    cmd: python stages/grasp_tray.py --params params.yaml
    deps:
      - stages/grasp_tray.py
      - src/rsn/figures.py
      - src/rsn/grasp/analysis/sigma_ref.py
      - src/rsn/grasp/analysis/traces.py
      - src/rsn/grasp/analysis/tray_metrics.py
      - src/rsn/grasp/control/adaptive.py
      - src/rsn/grasp/control/forces.py
      - src/rsn/grasp/control/motions.py
      - src/rsn/grasp/control/protocols.py
      - src/rsn/grasp/control/sensor_calibration.py
      - src/rsn/grasp/figures/tray.py
      - src/rsn/grasp/grasp_tray.py
      - src/rsn/grasp/perception/camera.py
      - src/rsn/grasp/perception/depth_model.py
      - src/rsn/grasp/perception/pose.py
      - src/rsn/grasp/sim/end_effector.py
      - src/rsn/grasp/sim/full_tray.py
      - src/rsn/grasp/sim/geometry.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/sim/magnet.py
      - src/rsn/grasp/sim/mount.py
      - src/rsn/grasp/sim/piles.py
      - src/rsn/grasp/sim/vec3.py
      - src/rsn/grasp/sim/world.py
      - src/rsn/grasp/studies/paired_scene.py
      - src/rsn/grasp/studies/tray_clearing.py
      - src/rsn/io.py
      - src/rsn/memo.py
      - src/rsn/seeding.py
      - src/rsn/stats.py
      - ${paths.params_check}
      - ${paths.grasp_sigma}
      - ${paths.grasp_depth_model}
    params:
      - seed
      - grasp.tray
      - grasp.standing_fraction
      - grasp.settle_s
      - grasp.dynamic_margin_mm
      - grasp.rig
      - grasp.calibration
      - grasp.camera
      - grasp.pose
      - grasp.noise
      - grasp.control
      - grasp.adaptive
    outs:
      - ${paths.grasp_tray_attempts}
      - ${paths.grasp_tray}:
          cache: false
      - ${paths.grasp_tray_figures}/tray_snapshots.png:
          cache: false
      - ${paths.grasp_tray_figures}/tray_remaining.png:
          cache: false
      # Per-unit results (rsn.memo), kept across runs (persist) so that a killed study resumes
      # where it stopped; a cache, never a result (the other outs are the same bytes without it).
      # In the DVC cache, like segment_grabcut's memo, so that a clone or a temporary experiment
      # workspace checks it out instead of rerunning the stage (data/ is not in git).
      - ${paths.grasp_memo_tray}:
          persist: true

  grasp_pose_figure:
    cmd: python stages/grasp_pose_figure.py --params params.yaml
    deps:
      - stages/grasp_pose_figure.py
      - src/rsn/figures.py
      - src/rsn/grasp/analysis/sigma_ref.py
      - src/rsn/grasp/analysis/traces.py
      - src/rsn/grasp/figures/grasping.py
      - src/rsn/grasp/grasp_calibrate_sigma.py
      - src/rsn/grasp/grasp_pose_figure.py
      - src/rsn/grasp/perception/camera.py
      - src/rsn/grasp/perception/depth_model.py
      - src/rsn/grasp/perception/pose.py
      - src/rsn/grasp/sim/end_effector.py
      - src/rsn/grasp/sim/geometry.py
      - src/rsn/grasp/sim/instruments.py
      - src/rsn/grasp/sim/magnet.py
      - src/rsn/grasp/sim/mount.py
      - src/rsn/grasp/sim/piles.py
      - src/rsn/grasp/sim/vec3.py
      - src/rsn/grasp/sim/world.py
      - src/rsn/imagestore.py
      - src/rsn/seeding.py
      - src/rsn/stats.py
      - ${paths.params_check}
      - ${paths.segmentation_set}
      - ${paths.grasp_sigma}
      - ${paths.grasp_pile_labels}
    params:
      - seed
      - grasp.validation
      - grasp.settle_s
      - grasp.rig
      - grasp.camera
      - grasp.pose.hough
      - grasp.figure
    outs:
      - ${paths.grasp_pose}:
          cache: false
      - ${paths.grasp_figures}/fig6_pose.png:
          cache: false

  # The claims and the report's tables are data, not params: files of conf/ outside
  # params.yaml (DVC parses params.yaml once per stage), listed here as deps; their ${...}
  # resolve against the params listed (report.paper: the paper's numbers).
  claims:
    cmd: python stages/claims.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/claims.py
      - src/rsn/figures.py
      - src/rsn/report/claims.py
      - src/rsn/report/claims_figure.py
      - src/rsn/report/metrics.py
      - src/rsn/report/tables.py
      - src/rsn/report/verdicts.py
      - ${paths.report_claims}
      - ${paths.segmentation_reports}/metrics.json
      - ${paths.grasp_metrics}
      - ${paths.grasp_reports}/details.json
      - ${paths.grasp_pose}
      - ${paths.recognition_reports}/metrics.json
    params:
      - report.paper
    outs:
      - ${paths.claims}:
          cache: false
      - ${paths.headline}:
          cache: false
      - ${paths.claims_figure}:
          cache: false

  report:
    cmd: python stages/report.py --params params.yaml
    deps:
      - ${paths.params_check}
      - stages/report.py
      - src/rsn/report/report.py
      - src/rsn/report/metrics.py
      - src/rsn/report/provenance.py
      - src/rsn/report/render.py
      - src/rsn/report/tables.py
      - src/rsn/report/verdicts.py
      - ${paths.report_claims}
      - ${paths.report_experiments}
      - ${paths.report_figures}
      - ${paths.claims}
      - ${paths.claims_figure}
      - ${paths.augment_reports}/segmentation.json
      - ${paths.augment_reports}/recognition.json
      - ${paths.segmentation_reports}/metrics.json
      - ${paths.segmentation_reports}/figures
      - ${paths.grasp_metrics}
      - ${paths.grasp_depth_model}
      - ${paths.grasp_pose}
      - ${paths.grasp_tray}
      - ${paths.grasp_figures}
      - ${paths.recognition_reports}/metrics.json
      - ${paths.recognition_reports}/robustness.json
      - ${paths.recognition_reports}/figures
    params:
      - report
      - profile
      # Each experiment's table is printed with the config section it ran on.
      - augment
      - segmentation
      - grasp
      - recognition
    outs:
      - ${paths.report_md}:
          cache: false
      - ${paths.report_html}:
          cache: false

# What `dvc metrics show` and `dvc exp show` list: one small file of headline numbers (the
# claims' `headline` names, conf/report/claims.yaml, and the verdict counts), so both fit a
# terminal. The detail (intervals, per-fold numbers, the search trial) stays in the stages' JSON
# outputs: `dvc metrics show reports/recognition/metrics.json` shows any of them, and
# `python -m rsn.pipeline.sweep --dvc-exps --metric FILE:KEY` compares experiments on any of them.
metrics:
  - ${paths.headline}

plots:
  - segmentation PR curves (grouped, the compared frames):
      template: simple
      x: recall
      y:
        reports/segmentation/pr/grouped_proposed.csv: precision
        reports/segmentation/pr/grouped_proposed_plus.csv: precision
        reports/segmentation/pr/grouped_grabcut.csv: precision
        reports/segmentation/pr/grouped_snake.csv: precision
      x_label: recall
      y_label: precision
  - segmentation PR curves (ungrouped, the compared frames):
      template: simple
      x: recall
      y:
        reports/segmentation/pr/ungrouped_proposed.csv: precision
        reports/segmentation/pr/ungrouped_grabcut.csv: precision
        reports/segmentation/pr/ungrouped_snake.csv: precision
      x_label: recall
      y_label: precision
  - recognition confusion (best feature + classifier, out-of-fold):
      template: confusion
      x: predicted
      y:
        reports/recognition/confusion.csv: actual
  - ${paths.claims_figure}
  - ${paths.grasp_figures}/fig6_pose.png
  - ${paths.grasp_figures}/fig8_trace.png
  - ${paths.grasp_figures}/fig13_success.png
  - ${paths.grasp_figures}/sensing_bench.png
  - ${paths.grasp_figures}/sensitivity.png
  - ${paths.grasp_tray_figures}/tray_snapshots.png
  - ${paths.grasp_tray_figures}/tray_remaining.png

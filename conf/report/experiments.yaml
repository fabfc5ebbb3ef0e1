# The report's experiment tables: one table per metrics file, each row a number of ours (`key`,
# and `spread`: dotted paths into the metrics JSON) beside the paper's (`paper`, by interpolation
# into report.paper, or null). Data, not parameters: this file is not in the Hydra defaults list,
# so it is not in params.yaml; stage `report` lists it as a dep (paths.report_experiments) and
# resolves its ${...} against the composed configuration (rsn.report.tables).
experiments:
  - name: Instrument pack segmentation (Figure 11, grouped 10-fold CV; every method on the same 60 frames, one rotation per original, unless marked all 480)
    metrics: ${paths.segmentation_reports}/metrics.json
    config: segmentation
    rows:
      - {label: "proposed: max F1", paper: "${report.paper.segmentation.max_f1.proposed}", key: grouped.proposed.max_f1}
      - {label: "proposed: max F1, 95% interval low", paper: null, key: grouped.proposed.max_f1_ci.low}
      - {label: "proposed: max F1, 95% interval high", paper: null, key: grouped.proposed.max_f1_ci.high}
      - {label: "grabCut (full resolution, iterations by training folds): max F1", paper: "${report.paper.segmentation.max_f1.grabcut}", key: grouped.grabcut.max_f1}
      - {label: "grabCut: max F1, 95% interval low", paper: null, key: grouped.grabcut.max_f1_ci.low}
      - {label: "grabCut: max F1, 95% interval high", paper: null, key: grouped.grabcut.max_f1_ci.high}
      - {label: "snake (kind by training folds): max F1", paper: "${report.paper.segmentation.max_f1.snake}", key: grouped.snake.max_f1}
      - {label: "snake: max F1, 95% interval low", paper: null, key: grouped.snake.max_f1_ci.low}
      - {label: "snake: max F1, 95% interval high", paper: null, key: grouped.snake.max_f1_ci.high}
      - {label: "proposed - grabCut: max F1 (paired)", paper: null, key: grouped.paired.proposed-grabcut.max_f1}
      - {label: "proposed - snake: max F1 (paired)", paper: null, key: grouped.paired.proposed-snake.max_f1}
      - {label: "proposed: AUC", paper: null, key: grouped.proposed.auc}
      - {label: "grabCut: AUC", paper: null, key: grouped.grabcut.auc}
      - {label: "snake: AUC", paper: null, key: grouped.snake.auc}
      - {label: "proposed: max F1, all 480 frames", paper: "${report.paper.segmentation.max_f1.proposed}", key: grouped.proposed_all_frames.max_f1}
      - {label: "variant proposed+ (smoothed ratio, by inner CV): max F1, all 480 frames", paper: null, key: grouped.proposed_plus_all_frames.max_f1}
      - {label: "proposed+: max F1, all 480 frames, 95% interval low", paper: null, key: grouped.proposed_plus_all_frames.max_f1_ci.low}
      - {label: "proposed+: max F1, all 480 frames, 95% interval high", paper: null, key: grouped.proposed_plus_all_frames.max_f1_ci.high}
      - {label: "proposed+ - proposed: max F1, all 480 frames (paired)", paper: null, key: grouped.paired.proposed_plus_all_frames-proposed_all_frames.max_f1}
      - {label: "mayo mask IoU vs the authors' masks", paper: null, key: mayo_iou}
  - name: Reactive vs open-loop grasping (Figure 13; the paper's protocol, 10 picks per type and protocol, and a powered study of paired scenes; Wilson 95% intervals on rates, Newcombe's on paired differences) and the sensing bench
    metrics: ${paths.grasp_reports}/metrics.json
    config: grasp
    rows:
      - {label: "paper protocol: RG pick success rate", paper: "${report.paper.grasping.success_rate.rg}", key: rg.success_rate}
      - {label: "paper protocol: RG pick success, 95% interval low", paper: null, key: rg.success_ci.low}
      - {label: "paper protocol: RG pick success, 95% interval high", paper: null, key: rg.success_ci.high}
      - {label: "paper protocol: OLG pick success rate", paper: "${report.paper.grasping.success_rate.olg}", key: olg.success_rate}
      - {label: "paper protocol: OLG pick success, 95% interval low", paper: null, key: olg.success_ci.low}
      - {label: "paper protocol: OLG pick success, 95% interval high", paper: null, key: olg.success_ci.high}
      - {label: "paper protocol: RG false alarms per successful pick", paper: "${report.paper.grasping.false_alarm_rate.rg}", key: rg.false_alarm_rate}
      - {label: "paper protocol: RG false alarms per success, 95% interval high", paper: null, key: rg.false_alarm_ci.high}
      - {label: "paper protocol: OLG false alarms per successful pick", paper: "${report.paper.grasping.false_alarm_rate.olg}", key: olg.false_alarm_rate}
      - {label: "paper protocol: OLG false alarms per success, 95% interval high", paper: null, key: olg.false_alarm_ci.high}
      - {label: "paper protocol: RG false alarms per trial", paper: null, key: rg.false_alarms_per_trial}
      - {label: "paper protocol: OLG false alarms per trial", paper: null, key: olg.false_alarms_per_trial}
      - {label: "paper protocol: paired one-tailed t-test p (per-type success rates)", paper: "${report.paper.grasping.p_value}", key: p_value}
      - {label: "paper protocol: RG - OLG success (paired scenes)", paper: null, key: rg_minus_olg}
      - {label: "paper protocol: exact McNemar p, one-sided (paired scenes)", paper: null, key: mcnemar_p}
      - {label: "paper protocol: share of false alarms on the scalpel", paper: "${report.paper.grasping.scalpel_false_alarm_share}", key: false_alarm_share.share}
      - {label: "paper protocol: RG median misalignment at switch-on (deg)", paper: null, key: rg.misalignment_deg.median}
      - {label: "paper protocol: OLG median misalignment at switch-on (deg)", paper: null, key: olg.misalignment_deg.median}
      - {label: "powered: scenes per protocol", paper: null, key: powered.n_per_protocol}
      - {label: "powered: RG pick success rate", paper: "${report.paper.grasping.success_rate.rg}", key: powered.success.rg.rate}
      - {label: "powered: RG pick success, 95% interval low", paper: null, key: powered.success.rg.ci.low}
      - {label: "powered: RG pick success, 95% interval high", paper: null, key: powered.success.rg.ci.high}
      - {label: "powered: OLG pick success rate", paper: "${report.paper.grasping.success_rate.olg}", key: powered.success.olg.rate}
      - {label: "powered: OLG pick success, 95% interval low", paper: null, key: powered.success.olg.ci.low}
      - {label: "powered: OLG pick success, 95% interval high", paper: null, key: powered.success.olg.ci.high}
      - {label: "powered: RG - OLG success", paper: null, key: powered.success.rg_minus_olg}
      - {label: "powered: RG - OLG success, 95% interval low", paper: null, key: powered.success.rg_minus_olg_ci.low}
      - {label: "powered: RG - OLG success, 95% interval high", paper: null, key: powered.success.rg_minus_olg_ci.high}
      - {label: "powered: exact McNemar p, one-sided, RG better", paper: "${report.paper.grasping.p_value}", key: powered.mcnemar_p}
      - {label: "powered: paired one-tailed t-test p (per-type success rates)", paper: "${report.paper.grasping.p_value}", key: powered.t_test_p}
      - {label: "powered: RG - OLG success: range over scene batches", paper: null, key: powered.batch_spread.rg_minus_olg_range}
      - {label: "powered: RG false alarms per successful pick", paper: "${report.paper.grasping.false_alarm_rate.rg}", key: powered.false_alarms.rg.per_success}
      - {label: "powered: RG false alarms per success, 95% interval low", paper: null, key: powered.false_alarms.rg.per_success_ci.low}
      - {label: "powered: RG false alarms per success, 95% interval high", paper: null, key: powered.false_alarms.rg.per_success_ci.high}
      - {label: "powered: OLG false alarms per successful pick", paper: "${report.paper.grasping.false_alarm_rate.olg}", key: powered.false_alarms.olg.per_success}
      - {label: "powered: OLG false alarms per success, 95% interval high", paper: null, key: powered.false_alarms.olg.per_success_ci.high}
      - {label: "powered: RG - OLG false alarms per trial", paper: null, key: powered.false_alarms.rg_minus_olg}
      - {label: "powered: share of false alarms on the scalpel", paper: "${report.paper.grasping.scalpel_false_alarm_share}", key: powered.false_alarms.scalpel_share}
      - {label: "powered: RG misalignment at switch-on, median (deg)", paper: null, key: powered.misalignment_deg.rg.median}
      - {label: "powered: RG misalignment at switch-on, p90 (deg)", paper: null, key: powered.misalignment_deg.rg.p90}
      - {label: "powered: OLG misalignment at switch-on, median (deg)", paper: null, key: powered.misalignment_deg.olg.median}
      - {label: "powered: OLG misalignment at switch-on, p90 (deg)", paper: null, key: powered.misalignment_deg.olg.p90}
      - {label: "beyond the paper, powered: ARG (adaptive current) pick success rate", paper: null, key: powered_arg.success.arg.rate}
      - {label: "powered: ARG pick success, 95% interval low", paper: null, key: powered_arg.success.arg.ci.low}
      - {label: "powered: ARG pick success, 95% interval high", paper: null, key: powered_arg.success.arg.ci.high}
      - {label: "powered: RG - ARG success (paired)", paper: null, key: powered_arg.success.rg_minus_arg}
      - {label: "powered: exact McNemar p, one-sided, RG succeeds more than ARG", paper: null, key: powered_arg.mcnemar_p}
      - {label: "powered: ARG false alarms per trial", paper: null, key: powered_arg.false_alarms.arg.per_trial}
      - {label: "powered: ARG false alarms per trial, 95% interval high", paper: null, key: powered_arg.false_alarms.arg.per_trial_ci.high}
      - {label: "powered: RG false alarms per trial", paper: null, key: powered_arg.false_alarms.rg.per_trial}
      - {label: "powered: OLG false alarms per trial", paper: null, key: powered.false_alarms.olg.per_trial}
      - {label: "powered: exact McNemar p, one-sided, RG lifts several more often than ARG", paper: null, key: powered_arg.false_alarms.mcnemar_p}
      - {label: "powered: time per pick, OLG (simulated s)", paper: null, key: powered_protocols.olg.time_per_pick_s.mean}
      - {label: "powered: time per pick, RG (simulated s)", paper: null, key: powered_protocols.rg.time_per_pick_s.mean}
      - {label: "powered: time per pick, ARG (simulated s)", paper: null, key: powered_protocols.arg.time_per_pick_s.mean}
      - {label: "powered: optical normal error, flat piles, median (deg)", paper: null, key: normal_error_deg.flat.optical.median}
      - {label: "powered: optical normal error, flat piles, p90 (deg)", paper: null, key: normal_error_deg.flat.optical.p90}
      - {label: "powered: optical normal error, standing piles, median (deg)", paper: null, key: normal_error_deg.standing.optical.median}
      - {label: "powered: optical normal error, standing piles, p90 (deg)", paper: null, key: normal_error_deg.standing.optical.p90}
      - {label: "powered: approach error with the hand-eye error, flat piles, median (deg)", paper: null, key: normal_error_deg.flat.approach.median}
      - {label: "dose-response: added error at which OLG's fitted curve falls to the paper's 0.64 (deg)", paper: null, key: dose_response.olg_error_at_paper_rate}
      - {label: "dose-response: that error, 95% interval low", paper: null, key: dose_response.olg_error_at_paper_rate_ci.low}
      - {label: "dose-response: that error, 95% interval high", paper: null, key: dose_response.olg_error_at_paper_rate_ci.high}
      - {label: "dose-response: OLG logistic slope (per deg)", paper: null, key: dose_response.olg.slope}
      - {label: "dose-response: RG logistic slope (per deg)", paper: null, key: dose_response.rg.slope}
      - {label: "sensing bench: median tilt error, tilts up to 20 deg (deg)", paper: null, key: sensing.tilt_error_median_deg}
      - {label: "sensing bench: p90 tilt error, tilts up to 20 deg (deg)", paper: null, key: sensing.tilt_error_p90_deg}
      - {label: "sensing bench: correlation of estimated and true tilt", paper: null, key: sensing.tilt_correlation}
  - name: "The rig's depth camera against the dataset's Kinect images (grasp_depth_model; statistics of the held-out half of the 60 originals, the camera fitted on the other half; levels are 8-bit depth levels, about a millimetre)"
    metrics: ${paths.grasp_depth_model}
    config: grasp.depth_model
    rows:
      - {label: "dataset: tray patch noise, 8 x 8 plane residual (levels)", paper: null, key: real.patch_noise.mean}
      - {label: "kinect camera: tray patch noise (levels)", paper: null, key: synthetic.kinect.patch_noise}
      - {label: "ideal camera: tray patch noise (levels)", paper: null, key: synthetic.ideal.patch_noise}
      - {label: "dataset: noise autocorrelation at 2 px", paper: null, key: real.autocorrelation_2.mean}
      - {label: "kinect camera: noise autocorrelation at 2 px", paper: null, key: synthetic.kinect.autocorrelation_2}
      - {label: "ideal camera: noise autocorrelation at 2 px", paper: null, key: synthetic.ideal.autocorrelation_2}
      - {label: "dataset: 10-90% depth edge rise across pile boundaries (px)", paper: null, key: real.edge_rise_depth.mean}
      - {label: "dataset: the same across the colour edge (px)", paper: null, key: real.edge_rise_colour.mean}
      - {label: "kinect camera: depth edge rise (px)", paper: null, key: synthetic.kinect.edge_rise_depth}
      - {label: "ideal camera: depth edge rise (px)", paper: null, key: synthetic.ideal.edge_rise_depth}
      - {label: "dataset: isolated steel's standout above the tray (levels)", paper: null, key: real.standout_isolated.mean}
      - {label: "kinect camera: isolated steel's standout (levels)", paper: null, key: synthetic.kinect.standout_isolated}
      - {label: "ideal camera: isolated steel's standout (levels)", paper: null, key: synthetic.ideal.standout_isolated}
      - {label: "KS test of the tray patch noise, p: kinect camera", paper: null, key: ks_p.kinect}
      - {label: "KS test of the tray patch noise, p: ideal camera", paper: null, key: ks_p.ideal}
  - name: "Instrument recognition (Figure 14, grouped 5-fold CV; caveat: each class is ONE physical instrument, so this tests new poses of the same 5 instruments, not new instruments)"
    metrics: ${paths.recognition_reports}/metrics.json
    config: recognition
    rows:
      - {label: "ROI-HOG + RBF SVM accuracy", paper: "${report.paper.recognition.best.accuracy}", key: accuracy.roi_hog.rbf_svm.mean, spread: accuracy.roi_hog.rbf_svm.std}
      - {label: "ROI-HOG + RBF SVM: 95% interval low (group bootstrap)", paper: null, key: accuracy.roi_hog.rbf_svm.ci.low}
      - {label: "ROI-HOG + RBF SVM: 95% interval high", paper: null, key: accuracy.roi_hog.rbf_svm.ci.high}
      - {label: "ROI-HOG - EFD, RBF SVM (paired)", paper: null, key: paired.rbf_svm.roi_hog_minus_efd}
      - {label: "ROI-HOG - HOG, RBF SVM (paired)", paper: null, key: paired.rbf_svm.roi_hog_minus_hog}
      - {label: "ROI-HOG + linear SVM accuracy", paper: null, key: accuracy.roi_hog.linear_svm.mean, spread: accuracy.roi_hog.linear_svm.std}
      - {label: "HOG + RBF SVM accuracy", paper: null, key: accuracy.hog.rbf_svm.mean, spread: accuracy.hog.rbf_svm.std}
      - {label: "EFD + RBF SVM accuracy", paper: null, key: accuracy.efd.rbf_svm.mean, spread: accuracy.efd.rbf_svm.std}
      - {label: "ROI-HOG distance: two variants of one original (standardised)", paper: null, key: instrument_distance.same_original}
      - {label: "ROI-HOG distance: two originals of one class (= one instrument)", paper: null, key: instrument_distance.same_class_other_original}
      - {label: "ROI-HOG distance: two classes", paper: null, key: instrument_distance.other_class}
  - name: Recognition robustness (perturbed test folds; background method chosen on training folds)
    metrics: ${paths.recognition_reports}/robustness.json
    config: recognition
    rows:
      - {label: "clean accuracy (chosen method)", paper: null, key: chosen.clean.accuracy}
      - {label: "worst padding cell accuracy (chosen)", paper: null, key: chosen.goal.padding_worst.accuracy}
      - {label: "worst middle-strength cell accuracy (chosen)", paper: null, key: chosen.goal.middle_worst.accuracy}
      - {label: "worst middle-strength lighting cell accuracy (chosen)", paper: null, key: chosen.goal.lighting_middle_worst.accuracy}
      - {label: "worst strongest lighting cell accuracy (chosen)", paper: null, key: chosen.goal.lighting_strongest_worst.accuracy}
      - {label: "clean accuracy, robust method (before the shadow-aware one)", paper: null, key: methods.robust.clean.accuracy}
      - {label: "worst middle-strength lighting cell accuracy, robust (before)", paper: null, key: methods.robust.goal.lighting_middle_worst.accuracy}
      - {label: "worst strongest lighting cell accuracy, robust (before)", paper: null, key: methods.robust.goal.lighting_strongest_worst.accuracy}
  - name: "Pose estimation on the dataset's real piles: the flat/standing call (sigma_h > sigma_ref) against 60 hand-labelled piles (labels/README.md); Wilson 95% intervals"
    metrics: ${paths.grasp_pose}
    config: grasp.camera
    rows:
      - {label: "labelled piles", paper: null, key: pose_real.n}
      - {label: "labelled standing", paper: null, key: pose_real.standing}
      - {label: "accuracy at this camera's sigma_ref", paper: null, key: pose_real.camera.accuracy}
      - {label: "accuracy at this camera's sigma_ref, 95% interval low", paper: null, key: pose_real.camera.interval.low}
      - {label: "accuracy at this camera's sigma_ref, 95% interval high", paper: null, key: pose_real.camera.interval.high}
      - {label: "piles called standing at this camera's sigma_ref", paper: null, key: pose_real.camera.called_standing}
      - {label: "accuracy at the ideal camera's sigma_ref", paper: null, key: pose_real.ideal.accuracy}
      - {label: "accuracy at the ideal camera's sigma_ref, 95% interval low", paper: null, key: pose_real.ideal.interval.low}
      - {label: "accuracy at the ideal camera's sigma_ref, 95% interval high", paper: null, key: pose_real.ideal.interval.high}
      - {label: "sigma_h against the labels: area under the ROC curve (any threshold)", paper: null, key: pose_real.auc}
      - {label: "all 301 real piles: share called standing", paper: null, key: called_standing_share}
  - name: Data augmentation (our sets against the authors')
    metrics: ${paths.augment_reports}/segmentation.json
    config: augment
    rows:
      - {label: "segmentation samples", paper: 480, key: samples}
      - {label: "colour PSNR vs image_rotated (dB, mean)", paper: null, key: vs_published.color_psnr_db.mean}
      - {label: "label mean IoU vs image_rotated", paper: null, key: vs_published.label_mean_iou.mean}
  - name: "Clearing a whole tray (beyond the paper): the Figure 12 tray of 31 instruments picked until empty or 3 x 31 attempts, paired trays per protocol; 95% percentile-bootstrap intervals over trays. Double picks per clearing attempt are the tray's false alarms per successful pick."
    metrics: ${paths.grasp_tray}
    config: grasp.tray
    rows:
      - {label: "tray, OLG: share of the tray cleared", paper: null, key: olg.cleared_fraction}
      - {label: "tray, OLG: share of the tray cleared, 95% interval low", paper: null, key: olg.cleared_fraction_ci.low}
      - {label: "tray, OLG: share of the tray cleared, 95% interval high", paper: null, key: olg.cleared_fraction_ci.high}
      - {label: "tray, OLG: attempts per instrument cleared", paper: null, key: olg.attempts_per_instrument}
      - {label: "tray, OLG: attempts per instrument cleared, 95% interval low", paper: null, key: olg.attempts_per_instrument_ci.low}
      - {label: "tray, OLG: attempts per instrument cleared, 95% interval high", paper: null, key: olg.attempts_per_instrument_ci.high}
      - {label: "tray, OLG: double picks per clearing attempt", paper: "${report.paper.grasping.false_alarm_rate.olg}", key: olg.double_pick_rate}
      - {label: "tray, OLG: double picks per clearing attempt, 95% interval low", paper: null, key: olg.double_pick_rate_ci.low}
      - {label: "tray, OLG: double picks per clearing attempt, 95% interval high", paper: null, key: olg.double_pick_rate_ci.high}
      - {label: "tray, OLG: instruments dropped off the tray, per tray", paper: null, key: olg.dropped_off_tray}
      - {label: "tray, OLG: instruments dropped off the tray, per tray, 95% interval low", paper: null, key: olg.dropped_off_tray_ci.low}
      - {label: "tray, OLG: instruments dropped off the tray, per tray, 95% interval high", paper: null, key: olg.dropped_off_tray_ci.high}
      - {label: "tray, OLG: trays emptied within the budget", paper: null, key: olg.trays_cleared}
      - {label: "tray, OLG: simulated seconds per tray", paper: null, key: olg.time_per_tray_s}
      - {label: "tray, RG: share of the tray cleared", paper: null, key: rg.cleared_fraction}
      - {label: "tray, RG: share of the tray cleared, 95% interval low", paper: null, key: rg.cleared_fraction_ci.low}
      - {label: "tray, RG: share of the tray cleared, 95% interval high", paper: null, key: rg.cleared_fraction_ci.high}
      - {label: "tray, RG: attempts per instrument cleared", paper: null, key: rg.attempts_per_instrument}
      - {label: "tray, RG: attempts per instrument cleared, 95% interval low", paper: null, key: rg.attempts_per_instrument_ci.low}
      - {label: "tray, RG: attempts per instrument cleared, 95% interval high", paper: null, key: rg.attempts_per_instrument_ci.high}
      - {label: "tray, RG: double picks per clearing attempt", paper: "${report.paper.grasping.false_alarm_rate.rg}", key: rg.double_pick_rate}
      - {label: "tray, RG: double picks per clearing attempt, 95% interval low", paper: null, key: rg.double_pick_rate_ci.low}
      - {label: "tray, RG: double picks per clearing attempt, 95% interval high", paper: null, key: rg.double_pick_rate_ci.high}
      - {label: "tray, RG: instruments dropped off the tray, per tray", paper: null, key: rg.dropped_off_tray}
      - {label: "tray, RG: instruments dropped off the tray, per tray, 95% interval low", paper: null, key: rg.dropped_off_tray_ci.low}
      - {label: "tray, RG: instruments dropped off the tray, per tray, 95% interval high", paper: null, key: rg.dropped_off_tray_ci.high}
      - {label: "tray, RG: trays emptied within the budget", paper: null, key: rg.trays_cleared}
      - {label: "tray, RG: simulated seconds per tray", paper: null, key: rg.time_per_tray_s}
      - {label: "tray, ARG: share of the tray cleared", paper: null, key: arg.cleared_fraction}
      - {label: "tray, ARG: share of the tray cleared, 95% interval low", paper: null, key: arg.cleared_fraction_ci.low}
      - {label: "tray, ARG: share of the tray cleared, 95% interval high", paper: null, key: arg.cleared_fraction_ci.high}
      - {label: "tray, ARG: attempts per instrument cleared", paper: null, key: arg.attempts_per_instrument}
      - {label: "tray, ARG: attempts per instrument cleared, 95% interval low", paper: null, key: arg.attempts_per_instrument_ci.low}
      - {label: "tray, ARG: attempts per instrument cleared, 95% interval high", paper: null, key: arg.attempts_per_instrument_ci.high}
      - {label: "tray, ARG: double picks per clearing attempt", paper: null, key: arg.double_pick_rate}
      - {label: "tray, ARG: double picks per clearing attempt, 95% interval low", paper: null, key: arg.double_pick_rate_ci.low}
      - {label: "tray, ARG: double picks per clearing attempt, 95% interval high", paper: null, key: arg.double_pick_rate_ci.high}
      - {label: "tray, ARG: instruments dropped off the tray, per tray", paper: null, key: arg.dropped_off_tray}
      - {label: "tray, ARG: instruments dropped off the tray, per tray, 95% interval low", paper: null, key: arg.dropped_off_tray_ci.low}
      - {label: "tray, ARG: instruments dropped off the tray, per tray, 95% interval high", paper: null, key: arg.dropped_off_tray_ci.high}
      - {label: "tray, ARG: trays emptied within the budget", paper: null, key: arg.trays_cleared}
      - {label: "tray, ARG: simulated seconds per tray", paper: null, key: arg.time_per_tray_s}

# Every claim of the paper, written once: what it says, where, the paper's number(s), its kind and
# where our evidence lies (dotted keys into a metrics file). Stage `claims` applies the rule of
# each kind (rsn.report.verdicts) and writes paths.claims; the report and the README show it.
# Data, not parameters: this file is not in the Hydra defaults list, so not in params.yaml;
# stages `claims` and `report` list it as a dep (paths.report_claims) and resolve its ${...}
# against the composed configuration (rsn.report.tables), so `report.paper.*` must be among
# the params of a stage that reads it.
claims_rule: >-
  A level is reproduced when the paper's number lies inside our 95% interval and the interval is
  no wider than the claim's tolerance, or when the whole interval is on the better side; not
  reproduced when the whole interval is on the worse side; inconclusive when the interval holds
  the paper's number but is too wide (with the samples that would decide it). An ordering is
  reproduced when a paired test on the same folds, originals or trials is significant (one-sided,
  5%) in the paper's direction, not reproduced when the interval of the difference excludes every
  difference of at least the claim's margin, inconclusive otherwise. A mechanism is reproduced
  when every measurement that shows it passes its check.
# A level claim's `short` name labels its row of the claims figure (paths.claims_figure).
# A claim with a `headline` name also writes its `ours` under that name into paths.headline,
# the one file of dvc.yaml's `metrics:` (with the verdict counts): a few short keys, so that
# `dvc metrics show` and `dvc exp show --md` fit a terminal. Intervals and the rest stay in
# paths.claims and the concerns' metrics files.
claims:
  # --- "Instrument Pack Segmentation Experiment", Figure 11 ------------------------------------
  - id: segmentation_level
    short: "proposed: max F1"
    headline: seg_max_f1
    claim: "The proposed segmentation reaches max F1 0.90"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: level
    paper: ${report.paper.segmentation.max_f1.proposed}
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.proposed.max_f1
    interval: grouped.proposed.max_f1_ci
    n: frames.compared
    better: higher
    tolerance: 0.03
    test: bootstrap over originals (rotations kept together), 95%
  - id: segmentation_beats_grabcut
    claim: "The proposed segmentation outperforms grabCut in max F1 (0.90 against 0.84)"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper: ["${report.paper.segmentation.max_f1.proposed}", "${report.paper.segmentation.max_f1.grabcut}"]
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.paired.proposed-grabcut.max_f1
    interval: grouped.paired.proposed-grabcut.max_f1_ci
    p: grouped.paired.proposed-grabcut.max_f1_p
    n: frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: segmentation_beats_snake
    claim: "The proposed segmentation outperforms the snake in max F1 (0.90 against 0.71)"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper: ["${report.paper.segmentation.max_f1.proposed}", "${report.paper.segmentation.max_f1.snake}"]
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.paired.proposed-snake.max_f1
    interval: grouped.paired.proposed-snake.max_f1_ci
    p: grouped.paired.proposed-snake.max_f1_p
    n: frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: segmentation_best_auc
    claim: "The proposed segmentation has a higher AUC than grabCut"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper: "highest AUC and max F1, followed by grabCut and last snake"
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.paired.proposed-grabcut.auc
    interval: grouped.paired.proposed-grabcut.auc_ci
    p: grouped.paired.proposed-grabcut.auc_p
    n: frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: grabcut_beats_snake
    claim: "grabCut outperforms the snake in max F1 (0.84 against 0.71)"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: ordering
    paper: ["${report.paper.segmentation.max_f1.grabcut}", "${report.paper.segmentation.max_f1.snake}"]
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.paired.grabcut-snake.max_f1
    interval: grouped.paired.grabcut-snake.max_f1_ci
    p: grouped.paired.grabcut-snake.max_f1_p
    n: frames.compared
    margin: 0.02
    test: paired bootstrap over originals, one-sided
  - id: grabcut_level
    short: "grabCut: max F1"
    headline: grabcut_max_f1
    claim: "grabCut reaches max F1 0.84"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: level
    paper: ${report.paper.segmentation.max_f1.grabcut}
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.grabcut.max_f1
    interval: grouped.grabcut.max_f1_ci
    n: frames.compared
    better: none
    tolerance: 0.03
    test: bootstrap over originals, 95%
  - id: snake_level
    short: "snake: max F1"
    claim: "The snake reaches max F1 0.71"
    section: Instrument Pack Segmentation Experiment (Figure 11)
    kind: level
    paper: ${report.paper.segmentation.max_f1.snake}
    metrics: ${paths.segmentation_reports}/metrics.json
    ours: grouped.snake.max_f1
    interval: grouped.snake.max_f1_ci
    n: frames.compared
    better: none
    tolerance: 0.03
    test: bootstrap over originals, 95%
  # --- "Reactive Grasping Experiment", Figure 13 ---------------------------------------------
  - id: rg_success_level
    short: "RG: pick success"
    headline: rg_success
    claim: "Reactive grasping picks with success rate 0.92"
    section: Reactive Grasping Experiment (Figure 13)
    kind: level
    paper: ${report.paper.grasping.success_rate.rg}
    metrics: ${paths.grasp_metrics}
    ours: powered.success.rg.rate
    interval: powered.success.rg.ci
    n: powered.n_per_protocol
    better: higher
    tolerance: 0.05
    test: Wilson 95% interval over the powered study's scenes
    diagnosis:
      text: >-
        of {n} scenes RG lost {weak} to a weak hold, {lift} in the lift, {transfer} in the transfer
        and {none} without contact; its face meets standing piles at a median {standing:.1f} deg at
        switch-on (flat piles {flat:.1f} deg)
      values:
        n: powered.n_per_protocol
        weak: powered.failures.rg.weak_hold
        lift: powered.failures.rg.lost_in_lift
        transfer: powered.failures.rg.lost_in_transfer
        none: powered.failures.rg.no_contact
        standing: powered.misalignment_deg.rg.per_pose.standing.median
        flat: powered.misalignment_deg.rg.per_pose.flat.median
  - id: olg_success_level
    short: "OLG: pick success"
    headline: olg_success
    claim: "Open-loop grasping picks with success rate 0.64"
    section: Reactive Grasping Experiment (Figure 13)
    kind: level
    paper: ${report.paper.grasping.success_rate.olg}
    metrics: ${paths.grasp_metrics}
    ours: powered.success.olg.rate
    interval: powered.success.olg.ci
    n: powered.n_per_protocol
    better: none
    tolerance: 0.05
    test: Wilson 95% interval over the powered study's scenes
    diagnosis:
      text: >-
        the rig's optical approach errs by a median {flat:.1f} deg on flat piles (p90 {flat90:.0f}
        deg) and {standing:.1f} deg on standing ones, and the dose-response curve brings OLG down to
        the paper's 0.64 only with {added:.1f} deg [{low:.1f}, {high:.1f}] of orientation error
        added to that approach (the rig's own error is the curve's 0 level, where OLG picks
        {at_zero:.2f})
      values:
        flat: normal_error_deg.flat.optical.median
        flat90: normal_error_deg.flat.optical.p90
        standing: normal_error_deg.standing.optical.median
        added: dose_response.olg_error_at_paper_rate
        low: dose_response.olg_error_at_paper_rate_ci.0
        high: dose_response.olg_error_at_paper_rate_ci.1
        at_zero: dose_response.olg.fitted.0
  - id: rg_beats_olg
    claim: "RG beats OLG in pick success (0.92 against 0.64, paired t-test p = 0.029)"
    section: Reactive Grasping Experiment (Figure 13)
    kind: ordering
    paper: ["${report.paper.grasping.success_rate.rg}", "${report.paper.grasping.success_rate.olg}"]
    metrics: ${paths.grasp_metrics}
    ours: powered.success.rg_minus_olg
    interval: powered.success.rg_minus_olg_ci
    p: powered.mcnemar_p
    n: powered.n_per_protocol
    margin: 0.05
    test: exact McNemar on the paired scenes, one-sided
    diagnosis:
      text: >-
        RG's face meets the target at a median {rg:.1f} deg at switch-on against OLG's {olg:.1f}
        deg (flat piles {rg_flat:.1f} / {olg_flat:.1f} deg), yet on the paired scenes RG succeeds
        only {difference:+.3f} more often
      values:
        rg: powered.misalignment_deg.rg.median
        olg: powered.misalignment_deg.olg.median
        rg_flat: powered.misalignment_deg.rg.per_pose.flat.median
        olg_flat: powered.misalignment_deg.olg.per_pose.flat.median
        difference: powered.success.rg_minus_olg
  - id: rg_beats_olg_paper_protocol
    claim: "On the paper's protocol (10 picks per type), RG beats OLG: per-type paired one-tailed t-test p = 0.029"
    section: Reactive Grasping Experiment (Figure 13)
    kind: ordering
    paper: ["${report.paper.grasping.success_rate.rg}", "${report.paper.grasping.success_rate.olg}"]
    metrics: ${paths.grasp_metrics}
    ours: rg_minus_olg
    interval: rg_minus_olg_ci
    p: p_value
    n: rg.trials
    margin: 0.05
    test: the paper's per-type paired one-tailed t-test (interval Newcombe's, paired scenes)
    diagnosis:
      text: >-
        {n} picks per protocol decide only a large gap: Newcombe's interval on RG - OLG is
        [{low:+.3f}, {high:+.3f}] (on the powered study's paired scenes: {powered:+.3f})
      values:
        n: rg.trials
        low: rg_minus_olg_ci.low
        high: rg_minus_olg_ci.high
        powered: powered.success.rg_minus_olg
  - id: rg_more_false_alarms
    claim: "RG has the higher false-alarm rate (13% against 6.3%)"
    section: Reactive Grasping Experiment
    kind: ordering
    paper: ["${report.paper.grasping.false_alarm_rate.rg}", "${report.paper.grasping.false_alarm_rate.olg}"]
    metrics: ${paths.grasp_metrics}
    ours: powered.false_alarms.rg_minus_olg
    interval: powered.false_alarms.rg_minus_olg_ci
    p: powered.false_alarms.mcnemar_p
    n: powered.n_per_protocol
    margin: 0.03
    test: exact McNemar on the paired scenes' false alarms per trial, one-sided
    diagnosis:
      text: >-
        a false alarm is a neighbour drawn along by the held part's flux, which both protocols
        meet alike: per trial RG {rg:.3f}, OLG {olg:.3f} ({total} false alarms in all)
      values:
        rg: powered.false_alarms.rg.per_trial
        olg: powered.false_alarms.olg.per_trial
        total: powered.false_alarms.total
  - id: rg_false_alarm_level
    short: "RG: false alarms per success"
    headline: rg_false_alarms
    claim: "6 of RG's 46 successful picks lift several instruments (13%)"
    section: Reactive Grasping Experiment
    kind: level
    paper: ${report.paper.grasping.false_alarm_rate.rg}
    metrics: ${paths.grasp_metrics}
    ours: powered.false_alarms.rg.per_success
    interval: powered.false_alarms.rg.per_success_ci
    n: powered.success.rg.count
    better: none
    tolerance: 0.05
    test: Wilson 95% interval over the successful picks
    diagnosis:
      text: >-
        RG's double picks are neighbours drawn along by the held part's flux, a pull the rig
        assumes (grasp.rig.magnet.propagation_force: no datasheet gives one); {scalpel} of its {count}
        come with the scalpel, the lightest part, which lifts a neighbour on
        {scalpel_rate:.2f} of its successes against {hemostat_rate:.2f} for the hemostat
      values:
        count: powered.false_alarms.rg.count
        scalpel: powered_protocols.rg.per_instrument.scalpel.false_alarms
        scalpel_rate: powered_protocols.rg.per_instrument.scalpel.false_alarm_rate
        hemostat_rate: powered_protocols.rg.per_instrument.hemostat.false_alarm_rate
  - id: scalpel_false_alarms
    short: "scalpel's share of false alarms"
    claim: "62% of all false alarms occur when picking the scalpel"
    section: Reactive Grasping Experiment
    kind: level
    paper: ${report.paper.grasping.scalpel_false_alarm_share}
    metrics: ${paths.grasp_metrics}
    ours: powered.false_alarms.scalpel_share
    interval: powered.false_alarms.scalpel_share_ci
    n: powered.false_alarms.total
    better: none
    tolerance: 0.10
    test: Wilson 95% interval over all false alarms
  - id: correction_improves_contact
    claim: "Orientation correction leads to better contact between the magnet and the instruments"
    section: Reactive Grasping Experiment
    kind: mechanism
    metrics: ${paths.grasp_metrics}
    checks:
      - {label: "RG median misalignment at switch-on, powered study (deg)", key: powered.misalignment_deg.rg.median, op: "<", than: powered.misalignment_deg.olg.median}
    test: face-to-surface misalignment at switch-on, per protocol, on the powered study's paired scenes
  - id: forces_measure_orientation
    claim: "The four force sensors give the contact orientation (the premise of the reactive loop)"
    section: Reactive Grasping Protocol
    kind: mechanism
    metrics: ${paths.grasp_metrics}
    checks:
      - {label: "median tilt error (deg)", key: sensing.tilt_error_median_deg, op: "<=", value: 2.0}
      - {label: "tilt correlation", key: sensing.tilt_correlation, op: ">=", value: 0.95}
    test: sensing bench, steel plate at known tilts 0-20 deg in 8 azimuths
    diagnosis:
      text: >-
        a narrow shank tilted about its own long axis touches the disc within a few millimetres of
        its centre and tilts it little: the Babcock's estimates correlate
        r = {babcock:.2f} with its tilt, the plate's r = {plate:.3f} (median error {plate_error:.2f}
        deg)
      values:
        babcock: {metrics: "${paths.grasp_reports}/details.json", key: sensing_per_surface.babcock.tilt_correlation}
        plate: {metrics: "${paths.grasp_reports}/details.json", key: sensing_per_surface.plate.tilt_correlation}
        plate_error: {metrics: "${paths.grasp_reports}/details.json", key: sensing_per_surface.plate.tilt_error_median_deg}
  # --- "Instrument Recognition Experiment", Figure 14 ----------------------------------------
  - id: recognition_level
    short: "ROI-HOG + RBF SVM: accuracy"
    headline: rec_accuracy
    claim: "ROI-HOG with an RBF SVM recognises the instruments with accuracy 0.948"
    section: Instrument Recognition Experiment (Figure 14)
    kind: level
    paper: ${report.paper.recognition.best.accuracy}
    metrics: ${paths.recognition_reports}/metrics.json
    ours: accuracy.roi_hog.rbf_svm.mean
    interval: accuracy.roi_hog.rbf_svm.ci
    n: cv.groups
    better: higher
    tolerance: 0.02
    test: bootstrap over groups of originals, 95%
  - id: roi_hog_beats_efd
    claim: "ROI-HOG outperforms EFD (RBF SVM)"
    section: Instrument Recognition Experiment (Figure 14)
    kind: ordering
    paper: "ROI-HOG best of the benchmark features"
    metrics: ${paths.recognition_reports}/metrics.json
    ours: paired.rbf_svm.roi_hog_minus_efd
    interval: paired.rbf_svm.roi_hog_minus_efd_ci
    p: paired.rbf_svm.roi_hog_minus_efd_p
    n: cv.groups
    margin: 0.01
    test: paired bootstrap over groups, one-sided
  - id: roi_hog_beats_hog
    claim: "ROI-HOG outperforms whole-image HOG (RBF SVM)"
    section: Instrument Recognition Experiment (Figure 14)
    kind: ordering
    paper: "ROI-HOG best of the benchmark features"
    metrics: ${paths.recognition_reports}/metrics.json
    ours: paired.rbf_svm.roi_hog_minus_hog
    interval: paired.rbf_svm.roi_hog_minus_hog_ci
    p: paired.rbf_svm.roi_hog_minus_hog_p
    n: cv.groups
    margin: 0.01
    test: paired bootstrap over groups, one-sided

# The report's parameters: its title and the paper's numbers. Its tables are data, not parameters,
# in files of this folder that are not in the Hydra defaults list (so not in params.yaml, which
# DVC parses once per stage): claims.yaml (the claims and their rule), experiments.yaml (the
# rows of ours beside the paper's) and figures.yaml. Stages `claims` and `report` list them as
# deps (paths.report_claims, paths.report_experiments, paths.report_figures) and resolve their
# ${...} against the composed configuration (rsn.report.tables).
title: "Finding a Needle in a Haystack: the paper's numbers beside ours"
# The paper's numbers, each written once, here and nowhere else (rows, figures and stages refer to
# them by interpolation or by listing `report.paper.<section>` among their params).
paper:
  # "Instrument Pack Segmentation Experiment", Figure 11: max F1 of each method.
  segmentation:
    max_f1: {proposed: 0.90, grabcut: 0.84, snake: 0.71}
  # "Reactive Grasping Experiment", Figure 13: 10 picks per instrument type per protocol; RG 6 false
  # alarms in 46 successful picks; 62 % of all false alarms on the scalpel.
  grasping:
    success_rate: {rg: 0.92, olg: 0.64}
    false_alarm_rate: {rg: 0.13, olg: 0.063}
    p_value: 0.029
    picks_per_instrument: 10
    rg_false_alarms: 6
    rg_successes: 46
    scalpel_false_alarm_share: 0.62
  # "Instrument Recognition Experiment", Figure 14: the best pair and its accuracy.
  recognition:
    best: {feature: roi_hog, classifier: rbf_svm, accuracy: 0.948}

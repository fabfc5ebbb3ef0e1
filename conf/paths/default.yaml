# Every file a stage reads or writes. dvc.yaml templates its deps/outs from these keys,
# so a path is written once, here, and never in code. One section per concern.
data: data
reports: reports
manifest: manifest/surgical-instrument-dataset.sha256
# The offline copy of the dataset archive, tried after dataset.sources; the environment variable
# RSN_DATASET_MIRROR replaces it, null means no mirror (and RSN_DATASET_MIRROR is ignored too).
dataset_mirror: ../shared/datasets/Surgical-Instrument-Dataset-master.zip
raw: ${.data}/raw
# download's token: the manifest's digest, written once every file of `raw` verified against it.
# The stages that read the dataset depend on it, not on the folder, so DVC need not walk the
# dataset's 5,425 files for each of them (download's own out still catches an edited file).
raw_verified: ${.data}/raw.verified.json
# check_params' token: every stage depends on it, so DVC checks the parameters first.
params_check: ${.reports}/params_check.json
# augment
augmented: ${.data}/augmented
segmentation_set: ${.augmented}/segmentation
recognition_published: ${.augmented}/recognition_published
recognition_regenerated: ${.augmented}/recognition_regenerated
augment_reports: ${.reports}/augment
# segmentation
segmentation: ${.data}/segmentation
segmentation_proposed: ${.segmentation}/proposed
segmentation_grabcut: ${.segmentation}/grabcut
segmentation_snake: ${.segmentation}/snake
segmentation_proposed_plus: ${.segmentation}/proposed_plus
# Per-frame results of the baselines, keyed by frame and parameters (kept across runs).
segmentation_cache: ${.segmentation}/cache
segmentation_reports: ${.reports}/segmentation
# grasp
grasp: ${.data}/grasp
grasp_traces: ${.grasp}/traces
grasp_trials: ${.grasp}/trials.csv
grasp_validation: ${.grasp}/sigma_validation.csv
grasp_sensing_bench: ${.grasp}/sensing_bench.csv
# Per-unit results of the grasp studies (rsn.memo), keyed by each unit's inputs and code, kept
# across runs: a killed study resumes where it stopped. Safe to delete (everything recomputes).
grasp_memo: ${.grasp}/memo
grasp_memo_simulate: ${.grasp_memo}/simulate
grasp_memo_tray: ${.grasp_memo}/tray
grasp_memo_sensing_bench: ${.grasp_memo}/sensing_bench
grasp_reports: ${.reports}/grasp
# grasp_check_logs' summary of the real robot's logs (grasp.source = logs) it validated
grasp_logs_check: ${.grasp_reports}/logs_check.json
grasp_sigma: ${.grasp_reports}/sigma.json
grasp_depth_model: ${.grasp_reports}/depth_model.json
grasp_simulation: ${.grasp_reports}/simulation.json
grasp_metrics: ${.grasp_reports}/metrics.json
grasp_pose: ${.grasp_reports}/pose.json
# the hand-labelled real piles (flat/standing) that grasp_pose_figure judges the call on
grasp_pile_labels: labels/real_pile_poses.csv
grasp_figures: ${.grasp_reports}/figures
# the tray study (grasp_tray): its attempt log, metrics and figures
grasp_tray_attempts: ${.grasp}/tray_attempts.csv
grasp_tray: ${.grasp_reports}/tray.json
grasp_tray_figures: ${.grasp_figures}
# recognition
recognition: ${.data}/recognition
recognition_reports: ${.reports}/recognition
# report
# The report's tables: data, not parameters, so files of conf/ outside the Hydra defaults list
# (not in params.yaml); the stages that read them list them as deps (rsn.report.tables).
conf: conf
report_claims: ${.conf}/report/claims.yaml
report_experiments: ${.conf}/report/experiments.yaml
report_figures: ${.conf}/report/figures.yaml
claims: ${.reports}/claims.json
headline: ${.reports}/headline.json
# every level claim, ours against the paper's number (stage claims; atop the report)
claims_figure: ${.reports}/figures/claims.png
report_html: ${.reports}/index.html
report_md: ${.reports}/REPORT.md

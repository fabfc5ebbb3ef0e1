# Every file a stage reads or writes. dvc.yaml templates its deps/outs from these keys,
# so a path is written once, here, and never in code. One section per concern.
data: data
reports: reports
manifest: manifest/surgical-instrument-dataset.sha256
raw: ${.data}/raw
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
segmentation_reports: ${.reports}/segmentation
# grasp
grasp: ${.data}/grasp
grasp_reports: ${.reports}/grasp
# recognition
recognition: ${.data}/recognition
recognition_reports: ${.reports}/recognition
# report
report_html: ${.reports}/index.html
report_md: ${.reports}/REPORT.md

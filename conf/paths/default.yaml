# Every file a stage reads or writes. dvc.yaml templates its deps/outs from these keys,
# so a path is written once, here, and never in code.
data: data
reports: reports
manifest: manifest/surgical-instrument-dataset.sha256
raw: ${.data}/raw
augmented: ${.data}/augmented

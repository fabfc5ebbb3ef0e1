# The pipeline. Paths come from params.yaml (`paths:`), so each is written once, in conf/paths.
# Each stage lists only the params it reads.
stages:
  download:
    cmd: python stages/download.py --params params.yaml
    deps:
      - stages/download.py
      - src/rsn/dataset.py
      - ${paths.manifest}
    params:
      - dataset
    outs:
      - ${paths.raw}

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

  augment_segmentation:
    cmd: python stages/augment_segmentation.py --params params.yaml
    deps:
      - stages/augment_segmentation.py
      - src/rsn/augment.py
      - src/rsn/augment_segmentation.py
      - src/rsn/labelme.py
      - src/rsn/imagestore.py
      - ${paths.raw}
    params:
      - augment.segmentation
    outs:
      - ${paths.segmentation_set}
      - ${paths.augment_reports}/segmentation.json:
          cache: false

  augment_recognition:
    cmd: python stages/augment_recognition.py --params params.yaml
    deps:
      - stages/augment_recognition.py
      - src/rsn/augment.py
      - src/rsn/augment_recognition.py
      - src/rsn/pca_lighting.py
      - src/rsn/imagestore.py
      - ${paths.raw}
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

metrics:
  - ${paths.augment_reports}/segmentation.json
  - ${paths.augment_reports}/recognition.json

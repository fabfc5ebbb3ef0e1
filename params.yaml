paths:
  data: data
  reports: reports
  manifest: manifest/surgical-instrument-dataset.sha256
  raw: data/raw
  augmented: data/augmented
dataset:
  repository: tian-zhou/Surgical-Instrument-Dataset
  commit: 4522ac1e20a63e3180bf87368e8a8bdb2d315e08
  timeout_s: 5
  sources:
  - https://github.com/tian-zhou/Surgical-Instrument-Dataset/archive/4522ac1e20a63e3180bf87368e8a8bdb2d315e08.zip
  - ../shared/datasets/Surgical-Instrument-Dataset-master.zip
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
tracking:
  enabled: true
  uri: sqlite:///mlflow.db
  experiment: rsn
profile:
  name: full
seed: 20170101

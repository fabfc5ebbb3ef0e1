paths:
  data: data
  reports: reports
  manifest: manifest/surgical-instrument-dataset.sha256
  raw: data/raw
  augmented: data/augmented
  segmentation_set: data/augmented/segmentation
  recognition_published: data/augmented/recognition_published
  recognition_regenerated: data/augmented/recognition_regenerated
  augment_reports: reports/augment
  segmentation: data/segmentation
  segmentation_reports: reports/segmentation
  grasp: data/grasp
  grasp_reports: reports/grasp
  recognition: data/recognition
  recognition_reports: reports/recognition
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
    compare_with_published: true
    n_jobs: 2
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
segmentation:
  folds: 10
grasp:
  trials_per_instrument: 10
recognition:
  folds: 5
tracking:
  enabled: true
  uri: sqlite:///mlflow.db
  experiment: rsn
profile:
  name: full
seed: 20170101

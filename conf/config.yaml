# Root of the Hydra composition. `dvc exp run -S key=value` composes this into params.yaml;
# `make params` does the same with no overrides (the committed params.yaml).
defaults:
  - paths: default
  - dataset: surgical_instrument
  - augment: paper
  - segmentation: paper
  - grasp: paper
  - recognition: paper
  - report: paper
  - tracking: local
  - profile: full
  - _self_
  - override hydra/launcher: joblib

# Every random choice in the pipeline derives its seed from this one.
seed: 20170101
# Worker processes of the parallel stages. Not a hashed param (no stage lists it in dvc.yaml):
# changing it changes how fast a stage runs, never what it writes.
jobs: 2
# Where the parallel loops run (rsn.pipeline.executor): loky = `jobs` local worker processes; dask = a Dask
# cluster, `jobs` tasks in flight: address local starts a LocalCluster of `jobs` single-threaded
# worker processes for the stage, tcp://HOST:8786 joins a running scheduler. Not a hashed param
# either: where a unit of work runs never changes what the loop returns.
executor:
  backend: loky
  address: local

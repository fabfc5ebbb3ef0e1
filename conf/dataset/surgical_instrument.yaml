# The authors' public dataset (GPL-3.0), sources tried in order.
repository: tian-zhou/Surgical-Instrument-Dataset
commit: 4522ac1e20a63e3180bf87368e8a8bdb2d315e08
# A source that does not answer within this many seconds is skipped for the next one.
timeout_s: 5
sources:
  - https://github.com/tian-zhou/Surgical-Instrument-Dataset/archive/4522ac1e20a63e3180bf87368e8a8bdb2d315e08.zip
  # Offline mirror; the environment variable RSN_DATASET_MIRROR replaces this path when set.
  - ../shared/datasets/Surgical-Instrument-Dataset-master.zip

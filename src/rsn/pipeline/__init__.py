"""The pipeline's plumbing: stage entry, configuration and schema, DVC stage contracts, MLflow
tracking, the executor, worker guard, sweeps and offline plots."""

# MLflow: the embedded local store unless MLFLOW_TRACKING_URI names another server. A relative
# SQLite path is relative to the main checkout's root (also from a queued DVC experiment's
# temporary copy); artifacts go beside it, in mlartifacts/.
enabled: true
uri: sqlite:///mlflow.db
experiment: rsn
# What a stage does when the tracking server (an http(s) MLFLOW_TRACKING_URI) does not answer
# within 5 s at its start: "fail" stops it before its work, with one line; "local" records the
# run in the embedded store of `uri` above and prints the command that copies it to
# the server later (python -m rsn.pipeline.tracking push ...).
unreachable: fail

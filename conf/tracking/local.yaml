# MLflow: the embedded local store unless MLFLOW_TRACKING_URI names another server.
enabled: true
uri: sqlite:///mlflow.db
experiment: rsn

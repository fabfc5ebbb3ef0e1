"""DVC stage ``recognize_search``: one hyperparameter trial, scored on the separate search split."""

from rsn.pipeline.cli import stage_main
from rsn.recognition.recognize_search import run

if __name__ == "__main__":
    stage_main("recognize_search", run)

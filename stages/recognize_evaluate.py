"""DVC stage ``recognize_evaluate``: grouped 5-fold CV of HOG / EFD / ROI-HOG x 5 classifiers."""

from rsn.pipeline.cli import stage_main
from rsn.recognition.recognize_evaluate import run

if __name__ == "__main__":
    stage_main("recognize_evaluate", run)

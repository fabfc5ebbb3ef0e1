"""DVC stage ``recognize_features``: foreground, ROI and HOG / EFD / ROI-HOG of every pad image."""

from rsn.pipeline.cli import stage_main
from rsn.recognition.recognize_features import run

if __name__ == "__main__":
    stage_main("recognize_features", run)

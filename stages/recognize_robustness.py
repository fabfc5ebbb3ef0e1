"""DVC stage ``recognize_robustness``: the chosen model and the chain under perturbations."""

from rsn.pipeline.cli import stage_main
from rsn.recognition.recognize_robustness import run

if __name__ == "__main__":
    stage_main("recognize_robustness", run)

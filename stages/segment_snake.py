"""DVC stage ``segment_snake``: the morphological geodesic active contour baseline."""

from rsn.pipeline.cli import stage_main
from rsn.segmentation.segment_snake import run

if __name__ == "__main__":
    stage_main("segment_snake", run)

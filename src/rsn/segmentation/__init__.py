"""Instrument pack segmentation (the paper's "Instrument Pack Segmentation" section).

Mayo-stand mask from depth (:mod:`.mayo`), 106-dimensional patch features
(:mod:`.patch_features`), per-class GMM codebooks of hue-saturation histograms
(:mod:`.codebook`), weighted histogram backprojection and the likelihood ratio of eq. 5
(:mod:`.backprojection`), the grabCut and morphological-snake baselines (:mod:`.baselines`),
cross-validation folds (:mod:`.folds`), precision-recall evaluation (:mod:`.evaluation`) and the
stages that chain them (:mod:`.proposed`, :mod:`.baseline_runs`, :mod:`.report`).
"""

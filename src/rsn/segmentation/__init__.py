"""Instrument pack segmentation (the paper's "Instrument Pack Segmentation" section).

Mayo-stand mask from depth (:mod:`.mayo`), 106-dimensional patch features
(:mod:`.patch_features`), per-class GMM codebooks of hue-saturation histograms
(:mod:`.codebook`, :mod:`.fold_codebooks`), weighted histogram backprojection and the likelihood
ratio of eq. 5 (:mod:`.backprojection`, :mod:`.fold_scores`), the smoothed-ratio variant
(:mod:`.level_maps`, :mod:`.variant_selection`), the grabCut and snake baselines
(:mod:`.baselines`, :mod:`.baseline_frames`, :mod:`.baseline_selection`), cross-validation folds
(:mod:`.folds`), precision-recall curves and bootstrap intervals (:mod:`.evaluation`,
:mod:`.method_curves`, :mod:`.bootstrap`), and one module per stage: :mod:`.segment_proposed`,
:mod:`.segment_proposed_plus`, :mod:`.segment_grabcut`, :mod:`.segment_snake` (both through
:mod:`.baseline_study`) and :mod:`.segment_report`.
"""

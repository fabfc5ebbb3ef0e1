"""Instrument recognition on the recognition pad (the paper's "Instrument Recognition" section).

Foreground from a background model of the empty pad (:mod:`.background`), the upright region
of interest (:mod:`.roi`), HOG / EFD / ROI-HOG features (:mod:`.features`), five classifiers
(:mod:`.classifiers`), grouped cross-validation (:mod:`.evaluation`) and the hyperparameter
search on a split separate from the test folds (:mod:`.recognize_search`).
"""

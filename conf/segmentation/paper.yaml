# Instrument pack segmentation ("Instrument Pack Segmentation" section and experiment).
folds: 10

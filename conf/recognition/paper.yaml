# Instrument recognition on the pad ("Instrument Recognition" section and experiment).
folds: 5

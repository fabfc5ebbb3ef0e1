# Pose estimation and the reactive grasping rig ("Reactive Grasping" section and experiment).
trials_per_instrument: 10

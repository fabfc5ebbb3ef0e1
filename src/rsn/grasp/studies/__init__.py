"""The experiments that run trials in the rig: paired scenes, whole trays and the benches."""

"""The grasping experiment's numbers from force traces, simulated or a real robot's (no
pybullet)."""

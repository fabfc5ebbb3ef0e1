"""The grasping figures."""

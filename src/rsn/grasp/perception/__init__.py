"""What the robot sees: the rig's depth camera and the pose of a pile (paper, "Pose Estimation")."""

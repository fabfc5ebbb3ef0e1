"""What the robot does: force sensing, the arm's motions and one controller per protocol."""

"""The physical world of the rig: the tray, the instruments, the magnet and the end effector on its
sensors."""

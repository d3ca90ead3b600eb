"""Frame sources: RELLIS-3D sequences (and the simulator's, in the same layout) and ROS bags, opened by ``sources.open_source``."""

"""Data sources: readers for recorded datasets (RELLIS-3D) and, later, bags and the simulator."""

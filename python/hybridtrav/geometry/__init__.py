"""Geometric traversability t_g (eq. 4 of the seed paper), Bellone's functions, the footprint check, robots."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.geometry.traversability": "GeometricTraversability GeometricTraversabilityConfig",
    "hybridtrav.geometry.bellone": "BelloneTraversability cost_from_traversability unevenness_point_descriptor",
    "hybridtrav.geometry.footprint_check": "FootprintChecker",
    "hybridtrav.geometry.robots": "RobotPreset FootprintConfig load_robot_preset robot_preset_names",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)

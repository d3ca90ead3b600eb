"""Geometric traversability t_g (eq. 4 of the seed paper), Bellone's functions, the footprint check, robots."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "GeometricTraversability": "hybridtrav.geometry.traversability",
    "GeometricTraversabilityConfig": "hybridtrav.geometry.traversability",
    "BelloneTraversability": "hybridtrav.geometry.bellone",
    "cost_from_traversability": "hybridtrav.geometry.bellone",
    "unevenness_point_descriptor": "hybridtrav.geometry.bellone",
    "FootprintChecker": "hybridtrav.geometry.footprint_check",
    "RobotPreset": "hybridtrav.geometry.robots",
    "FootprintConfig": "hybridtrav.geometry.robots",
    "load_robot_preset": "hybridtrav.geometry.robots",
    "robot_preset_names": "hybridtrav.geometry.robots",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

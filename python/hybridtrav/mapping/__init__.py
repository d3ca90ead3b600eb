"""Elevation mapping: the robot-centric probabilistic 2.5D map (the C++ ElevationMapper's Python face)."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.mapping.elevation_mapper": "ElevationMapper ElevationMapperConfig load_sensor_preset SENSOR_PRESETS",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)

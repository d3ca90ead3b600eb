"""Elevation mapping: the robot-centric probabilistic 2.5D map (the C++ ElevationMapper's Python face)."""

from hybridtrav import lazy_exports

_EXPORTS = {name: "hybridtrav.mapping.elevation_mapper"
            for name in ("ElevationMapper", "ElevationMapperConfig", "load_sensor_preset", "SENSOR_PRESETS")}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

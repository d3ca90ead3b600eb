"""hybridtrav: hybrid (semantic + geometric) terrain traversability cost maps for off-road robots.

The public names below are imported lazily, so that pure-Python parts (the ontology, the
segmentation network, the simulator) can be used without loading the compiled core, and so that
``import hybridtrav`` stays cheap. ``hybridtrav._core`` is the compiled C++ module.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# public name -> module that defines it
_LAZY_EXPORTS: dict[str, str] = {
    "GridMap": "hybridtrav._core",
    "rectangle_footprint": "hybridtrav._core",
    "PinholeCamera": "hybridtrav._core",
    "SemanticProjector": "hybridtrav.semantic_projector",
    "fuse_costs": "hybridtrav.fusion",
    "Frame": "hybridtrav.frame",
    "CameraCalibration": "hybridtrav.frame",
    "ElevationMapper": "hybridtrav.elevation_mapper",
    "GeometricTraversability": "hybridtrav.geometric_traversability",
    "GeometricTraversabilityConfig": "hybridtrav.geometric_traversability",
    "RobotPreset": "hybridtrav.geometric_traversability",
    "load_robot_preset": "hybridtrav.geometric_traversability",
    "BelloneTraversability": "hybridtrav.bellone_traversability",
    "cost_from_traversability": "hybridtrav.bellone_traversability",
    "unevenness_point_descriptor": "hybridtrav.bellone_traversability",
    "FootprintChecker": "hybridtrav.footprint_check",
    "ERFNet": "hybridtrav.segmentation",
    "Segmenter": "hybridtrav.segmentation",
    "TorchScriptSegmenter": "hybridtrav.segmentation",
    "OracleSegmenter": "hybridtrav.segmentation",
}

__all__ = ["__version__", *_LAZY_EXPORTS]


def __getattr__(name: str) -> Any:
    module_name = _LAZY_EXPORTS.get(name)
    if module_name is None:
        raise AttributeError(f"module 'hybridtrav' has no attribute {name!r}")
    value = getattr(importlib.import_module(module_name), name)
    globals()[name] = value  # cache: later look-ups skip __getattr__
    return value


def __dir__() -> list[str]:
    return sorted(__all__)

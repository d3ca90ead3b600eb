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
    "SemanticProjector": "hybridtrav.semantics.projector",
    "fuse_costs": "hybridtrav.semantics.fusion",
    "ontology": "hybridtrav.semantics.ontology",
    "Frame": "hybridtrav.pipeline.frame",
    "CameraCalibration": "hybridtrav.pipeline.frame",
    "ElevationMapper": "hybridtrav.mapping.elevation_mapper",
    "GeometricTraversability": "hybridtrav.geometry.traversability",
    "GeometricTraversabilityConfig": "hybridtrav.geometry.traversability",
    "RobotPreset": "hybridtrav.geometry.robots",
    "load_robot_preset": "hybridtrav.geometry.robots",
    "BelloneTraversability": "hybridtrav.geometry.bellone",
    "cost_from_traversability": "hybridtrav.geometry.bellone",
    "unevenness_point_descriptor": "hybridtrav.geometry.bellone",
    "FootprintChecker": "hybridtrav.geometry.footprint_check",
    "ERFNet": "hybridtrav.segmentation",
    "Segmenter": "hybridtrav.segmentation",
    "TorchScriptSegmenter": "hybridtrav.segmentation",
    "OracleSegmenter": "hybridtrav.segmentation",
    "Pipeline": "hybridtrav.pipeline.pipeline",
    "PipelineConfig": "hybridtrav.config.settings",
    "load_pipeline_config": "hybridtrav.config.settings",
    "replay": "hybridtrav.pipeline.runner",
}

__all__ = ["__version__", *_LAZY_EXPORTS]


def lazy_exports(package: str, exports: dict[str, str]):
    """``(__getattr__, __dir__)`` for a package whose public names load on first use.

    ``exports`` maps each public name to the module defining it. Used here and by the stage packages
    (``hybridtrav.pipeline`` ...), so that importing one module of a stage never loads the others.
    """
    namespace = importlib.import_module(package).__dict__

    def getattr_(name: str) -> Any:
        module_name = exports.get(name)
        if module_name is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = importlib.import_module(module_name)
        value = module if module_name.endswith(f".{name}") else getattr(module, name)  # a submodule itself
        namespace[name] = value  # cache: later look-ups skip __getattr__
        return value

    def dir_() -> list[str]:
        return sorted(set(namespace.get("__all__", ())) | set(exports))

    return getattr_, dir_


__getattr__, __dir__ = lazy_exports(__name__, _LAZY_EXPORTS)

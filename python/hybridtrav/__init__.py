"""hybridtrav: hybrid (semantic + geometric) terrain traversability cost maps for off-road robots.

The public names below are imported lazily, so that pure-Python parts (the ontology, the
segmentation network, the simulator) can be used without loading the compiled core, and so that
``import hybridtrav`` stays cheap. ``hybridtrav._core`` is the compiled C++ module.
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

# module -> the public names it defines
_LAZY_EXPORTS: dict[str, str] = {
    "hybridtrav._core": "GridMap rectangle_footprint PinholeCamera",
    "hybridtrav.semantics.projector": "SemanticProjector",
    "hybridtrav.semantics.fusion": "fuse_costs",
    "hybridtrav.semantics.ontology": "ontology",
    "hybridtrav.pipeline.frame": "Frame CameraCalibration",
    "hybridtrav.mapping.elevation_mapper": "ElevationMapper",
    "hybridtrav.geometry.traversability": "GeometricTraversability GeometricTraversabilityConfig",
    "hybridtrav.geometry.robots": "RobotPreset load_robot_preset",
    "hybridtrav.geometry.bellone": "BelloneTraversability cost_from_traversability unevenness_point_descriptor",
    "hybridtrav.geometry.footprint_check": "FootprintChecker",
    "hybridtrav.segmentation": "ERFNet Segmenter TorchScriptSegmenter OracleSegmenter",
    "hybridtrav.pipeline.pipeline": "Pipeline",
    "hybridtrav.config.settings": "PipelineConfig load_pipeline_config",
    "hybridtrav.pipeline.runner": "replay",
}

def lazy_exports(package: str, exports: dict[str, str]):
    """``(__getattr__, __dir__, __all__)`` for a package whose public names load on first use.

    ``exports`` maps each module to the (space-separated) public names it defines; a name that is the
    module's own last component stands for the module. Used here and by the stage packages
    (``hybridtrav.pipeline`` ...), so that importing one module of a stage never loads the others.
    """
    namespace = importlib.import_module(package).__dict__
    exports = {name: module for module, names in exports.items() for name in names.split()}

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

    return getattr_, dir_, sorted(exports)


__getattr__, __dir__, _public = lazy_exports(__name__, _LAZY_EXPORTS)
__all__ = ["__version__", *_public]

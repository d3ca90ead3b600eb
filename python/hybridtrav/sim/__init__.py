"""hybridtrav.sim: a procedural off-road world with exact ground truth, simulated sensors and a drive.

Public API (names load lazily; truth definitions in ``docs/sim.md``):

* :func:`generate_world` -> :class:`World` (``height``, ``class_at``, ``ground_class``, ``raycast``)
* :func:`traversability_truth` -> :class:`TraversabilityTruth`, with :class:`RobotLimits`
* LIDARs :func:`os1_64`, :func:`vlp_32c` (:class:`LidarModel`) and :func:`lidar_scan`
* :class:`PinholeCamera`, :class:`Appearance` and :func:`render`
* :func:`drive_poses`, :func:`simulate_odometry`, ``mount`` (fixed sensor extrinsics)
* :func:`simulate_sequence` with :class:`SimConfig`: a RELLIS-3D-layout sequence on disk
"""

from __future__ import annotations

import importlib
from typing import Any

_LAZY: dict[str, tuple[str, str | None]] = {
    "Appearance": ("hybridtrav.sim.appearance", "Appearance"),
    "PinholeCamera": ("hybridtrav.sim.camera_render", "PinholeCamera"),
    "Rendering": ("hybridtrav.sim.camera_render", "Rendering"),
    "render": ("hybridtrav.sim.camera_render", "render"),
    "OdometryNoise": ("hybridtrav.sim.drive", "OdometryNoise"),
    "drive_poses": ("hybridtrav.sim.drive", "drive_poses"),
    "simulate_odometry": ("hybridtrav.sim.drive", "simulate_odometry"),
    "LidarModel": ("hybridtrav.sim.lidar", "LidarModel"),
    "LidarScan": ("hybridtrav.sim.lidar", "LidarScan"),
    "os1_64": ("hybridtrav.sim.lidar", "os1_64"),
    "vlp_32c": ("hybridtrav.sim.lidar", "vlp_32c"),
    "lidar_scan": ("hybridtrav.sim.lidar", "scan"),
    "Primitives": ("hybridtrav.sim.objects", "Primitives"),
    "Terrain": ("hybridtrav.sim.terrain", "Terrain"),
    "flat_terrain": ("hybridtrav.sim.terrain", "flat_terrain"),
    "RayHits": ("hybridtrav.sim.world", "RayHits"),
    "World": ("hybridtrav.sim.world", "World"),
    "generate_world": ("hybridtrav.sim.world_gen", "generate_world"),
    "RobotLimits": ("hybridtrav.sim.ground_truth", "RobotLimits"),
    "TraversabilityTruth": ("hybridtrav.sim.ground_truth", "TraversabilityTruth"),
    "traversability_truth": ("hybridtrav.sim.ground_truth", "traversability_truth"),
    "SimConfig": ("hybridtrav.sim.sequence", "SimConfig"),
    "simulate_sequence": ("hybridtrav.sim.sequence", "simulate_sequence"),
    "mount": ("hybridtrav.sim.mount", None),
}

__all__ = [
    "Appearance",
    "LidarModel",
    "LidarScan",
    "OdometryNoise",
    "PinholeCamera",
    "Primitives",
    "RayHits",
    "Rendering",
    "RobotLimits",
    "SimConfig",
    "Terrain",
    "TraversabilityTruth",
    "World",
    "drive_poses",
    "flat_terrain",
    "generate_world",
    "lidar_scan",
    "mount",
    "os1_64",
    "render",
    "simulate_odometry",
    "simulate_sequence",
    "traversability_truth",
    "vlp_32c",
]


def __getattr__(name: str) -> Any:
    target = _LAZY.get(name)
    if target is None:
        raise AttributeError(f"module 'hybridtrav.sim' has no attribute {name!r}")
    module = importlib.import_module(target[0])
    value = module if target[1] is None else getattr(module, target[1])
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return __all__

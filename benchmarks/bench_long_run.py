"""Long run: 10,000 integrations with a map move each, over 10 km; memory and far-from-origin precision.

The robot drives 1 m per scan along a gently weaving path over rolling ground. Each scan is a few
thousand points of that ground seen from the sensor, computed from poses *relative to the start*, so
the same scans are fed to two mappers: one whose run starts at the origin and one whose run starts
at (10 km, -10 km). The map follows the robot (``move_to`` every scan). Figures: resident memory
(VmRSS) after 1k, 5k and 10k integrations, and whether the final maps' layers are bit-identical
(and their largest difference). ``long_run`` is shared with tests/python/mapping/test_elevation_mapper_long_run.py.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

OFFSET = (10_000.0, -10_000.0)
STEP = 1.0  # metres driven per scan


def rss_mib() -> float:
    """Resident set size of this process, from /proc/self/status, in MiB."""
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    raise RuntimeError("VmRSS not found in /proc/self/status")


def ground_height(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Rolling ground in run-relative coordinates (metres)."""
    return 0.4 * np.sin(0.11 * x) * np.cos(0.07 * y) + 0.1 * np.sin(0.5 * x + 0.3 * y)


def pose_relative(i: int) -> np.ndarray:
    """4x4 sensor pose i scans into the run, relative to its start (sensor 1.5 m above ground)."""
    s = i * STEP
    x, y = s, 6.0 * math.sin(s / 60.0)
    yaw = math.atan2(0.1 * math.cos(s / 60.0), 1.0)
    T = np.eye(4)
    T[:2, :2] = [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
    T[:3, 3] = (x, y, float(ground_height(np.array(x), np.array(y))) + 1.5)
    return T


def scan(i: int, T: np.ndarray, points: int, rng_seed: int = 7) -> np.ndarray:
    """(N, 3) float32 sensor-frame points of the ground within 8 m of the robot at pose T."""
    rng = np.random.default_rng(rng_seed + i)
    radius = 8.0 * np.sqrt(rng.uniform(0.02, 1.0, points))
    angle = rng.uniform(-math.pi, math.pi, points)
    x = T[0, 3] + radius * np.cos(angle)
    y = T[1, 3] + radius * np.sin(angle)
    world = np.stack([x, y, ground_height(x, y), np.ones_like(x)])
    return np.ascontiguousarray((np.linalg.inv(T) @ world)[:3].T, dtype=np.float32)


def long_run(integrations: int, points: int = 2000, checkpoints=(), length: float = 20.0) -> dict:
    """Feed the same scans to an origin run and a (10 km, -10 km) run; return RSS and the maps."""
    from hybridtrav import ElevationMapper

    config = {"length_x": length, "length_y": length, "resolution": 0.2}
    mappers = {name: ElevationMapper(config, center=c) for name, c in (("origin", (0.0, 0.0)), ("far", OFFSET))}
    rss: dict[int, float] = {}
    for i in range(integrations):
        T = pose_relative(i)
        points_sensor = scan(i, T, points)
        for name, mapper in mappers.items():
            pose = T.copy()
            if name == "far":
                pose[0, 3] += OFFSET[0]
                pose[1, 3] += OFFSET[1]
            mapper.move_to(pose[0, 3], pose[1, 3])
            mapper.integrate(points_sensor, pose, stamp=0.1 * i)
        if i + 1 in checkpoints:
            rss[i + 1] = rss_mib()
    maps = {name: mapper.map for name, mapper in mappers.items()}
    return {"rss": rss, "maps": maps, "distance": integrations * STEP}


def compare_maps(a, b) -> dict:
    """Layer by layer: bit-identical (NaN pattern included)? and the largest difference."""
    identical, worst = True, 0.0
    for name in a.layers:
        x, y = a[name], b[name]
        same_nan = np.array_equal(np.isnan(x), np.isnan(y))
        identical &= same_nan and np.array_equal(x, y, equal_nan=True)
        finite = ~np.isnan(x) & ~np.isnan(y)
        if finite.any():
            worst = max(worst, float(np.max(np.abs(x[finite].astype(np.float64) - y[finite]))))
        if not same_nan:
            worst = math.inf
    return {"identical": bool(identical), "max_abs_difference": worst}


def run(ctx) -> list[dict]:
    n = 1000 if ctx.quick else 10_000
    marks = (n // 10, n // 2, n)
    result = long_run(n, checkpoints=marks)
    cmp = compare_maps(result["maps"]["origin"], result["maps"]["far"])
    rows = [
        {"figure": f"resident memory after {k} integrations", "value": round(v, 1), "unit": "MiB",
         "target": "flat after warm-up", "note": "VmRSS; two 20 m x 20 m mappers at 0.2 m, 2000 points/scan, move_to every scan"}
        for k, v in result["rss"].items()
    ]
    growth = result["rss"][marks[2]] - result["rss"][marks[0]]
    rows.append({"figure": f"memory growth {marks[0]} -> {marks[2]} integrations", "value": round(growth, 2),
                 "unit": "MiB", "target": "~0", "note": f"over {result['distance'] / 1000:.0f} km driven"})
    rows.append({"figure": "final map at (10 km, -10 km) vs same run at the origin: layers bit-identical",
                 "value": float(cmp["identical"]), "unit": "bool", "target": "1",
                 "note": f"max |difference| {cmp['max_abs_difference']:.3g} m over all layers"})
    return rows

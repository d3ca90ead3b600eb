"""Fuzz ElevationMapper.integrate / predict / move_to and GridMap layer writes with fuzzed arrays.

Points are raw float32 from the fuzz bytes (NaN, inf, denormals, 1e38 included), the transform a
rotation about z plus a fuzzed translation (sometimes deliberately broken), the covariance fuzzed.
After each input the map must still be readable and a refused call must not have changed it.
"""

import math

import atheris
import numpy as np

import common

with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav import ElevationMapper, GridMap

MAPPER = ElevationMapper({"length_x": 8, "length_y": 8, "resolution": 0.5})
GRID = GridMap((4.0, 4.0), 1.0)
GRID.add_layer("a")


def state():
    snap = MAPPER.map
    return snap.center, [snap[name].tobytes() for name in snap.layers]


def transform(fdp) -> np.ndarray:
    yaw = fdp.ConsumeFloat() if fdp.ConsumeBool() else fdp.ConsumeFloatInRange(-4.0, 4.0)
    T = np.eye(4)
    c, s = (math.cos(yaw), math.sin(yaw)) if math.isfinite(yaw) else (yaw, yaw)
    T[:2, :2] = [[c, -s], [s, c]]
    T[:3, 3] = [fdp.ConsumeFloatInRange(-20.0, 20.0) for _ in range(3)]
    if fdp.ConsumeBool():
        T[fdp.ConsumeIntInRange(0, 3), fdp.ConsumeIntInRange(0, 3)] = fdp.ConsumeFloat()
    return T


def test_one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    action = fdp.ConsumeIntInRange(0, 3)
    before = state()
    try:
        if action == 0:
            raw = fdp.ConsumeBytes(12 * fdp.ConsumeIntInRange(0, 200))
            points = np.frombuffer(raw, dtype=np.float32).reshape(-1, 3).copy()
            cov = None
            if fdp.ConsumeBool():
                cov = np.array([fdp.ConsumeFloat() for _ in range(36)]).reshape(6, 6)
            MAPPER.integrate(points, transform(fdp), cov, fdp.ConsumeFloatInRange(0.0, 1e6))
        elif action == 1:
            MAPPER.predict(np.diag([fdp.ConsumeFloat() for _ in range(6)]), fdp.ConsumeFloat())
        elif action == 2:
            MAPPER.move_to(fdp.ConsumeFloat(), fdp.ConsumeFloat())
        else:
            raw = fdp.ConsumeBytes(4 * fdp.ConsumeIntInRange(0, 20))
            before_grid = GRID["a"].tobytes()
            values = np.frombuffer(raw, dtype=np.float32)
            try:
                GRID["a"] = values.reshape(4, -1) if values.size % 4 == 0 and values.size else values
            except common.REFUSALS:
                assert GRID["a"].tobytes() == before_grid
                raise
    except common.REFUSALS:
        assert state() == before, "a refused call changed the map"
        return
    MAPPER.map  # noqa: B018 (must stay readable)


if __name__ == "__main__":
    common.run(test_one_input)

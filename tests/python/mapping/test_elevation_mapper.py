"""hybridtrav.ElevationMapper from Python: configs and presets, fusion numbers, refusals, copies, moves."""

from __future__ import annotations

import threading

import hybridtrav
import numpy as np
import pytest
import yaml
from hybridtrav import _core
from hybridtrav.mapping.elevation_mapper import SENSOR_PRESETS, ElevationMapperConfig, load_sensor_preset

SENSOR_AT = np.array(
    [[1, 0, 0, 0.05], [0, 1, 0, 0.05], [0, 0, 1, 2.0], [0, 0, 0, 1]], dtype=np.float64
)


def small_config(**fusion) -> dict:
    """4 m x 4 m at 0.5 m; a laser with 0.1 m range noise only; no slope prior, no clean-up."""
    return {
        "length_x": 4.0,
        "length_y": 4.0,
        "resolution": 0.5,
        "sensor": {"type": "laser", "range_sigma": 0.1},
        "preprocessing": {"min_range": 0.0},
        "fusion": {"slope_prior": 0.0, **fusion},
        "cleanup": {"enabled": False},
    }


def below(*heights: float) -> np.ndarray:
    """Points straight below the sensor (2 m up) at the given map heights: vertical beams."""
    return np.array([[0.0, 0.0, h - 2.0] for h in heights], dtype=np.float32)


def centre(grid, layer: str) -> float:
    row, col = grid.index_of(0.05, 0.05)
    return float(grid[layer][row, col])


def test_shipped_defaults_match_the_model_and_the_core():
    shipped = ElevationMapperConfig.defaults()
    assert shipped == ElevationMapperConfig()
    core = _core.MapperConfig()
    for section in ("preprocessing", "fusion", "motion", "cleanup", "bounds"):
        for key, value in getattr(shipped, section).model_dump().items():
            assert getattr(getattr(core, section), key) == pytest.approx(value), f"{section}.{key}"
    assert (core.length_x, core.length_y, core.resolution) == (40.0, 40.0, 0.1)
    assert shipped.sensor == ElevationMapperConfig(sensor="ouster_os1_64").sensor


@pytest.mark.parametrize("name", SENSOR_PRESETS)
def test_every_sensor_preset_builds_a_mapper(name):
    preset = load_sensor_preset(name)
    assert preset["type"] in ("laser", "structured_light", "stereo")
    mapper = hybridtrav.ElevationMapper({"sensor": name, "length_x": 4.0, "length_y": 4.0})
    assert mapper.config.sensor.type == preset["type"]


def test_config_from_yaml_path_and_refusals(tmp_path):
    path = tmp_path / "mapper.yaml"
    path.write_text(
        yaml.safe_dump(
            {"resolution": 0.2, "sensor": "kinect_v1", "fusion": {"mahalanobis_threshold": 3.0}}
        )
    )
    mapper = hybridtrav.ElevationMapper(path)
    assert mapper.config.resolution == 0.2 and mapper.config.fusion.mahalanobis_threshold == 3.0
    assert mapper.map.shape == (200, 200)
    with pytest.raises(FileNotFoundError):
        hybridtrav.ElevationMapper(tmp_path / "missing.yaml")
    with pytest.raises(ValueError, match="unknown sensor preset 'sonar'"):
        ElevationMapperConfig(sensor="sonar")
    with pytest.raises(ValueError, match="mahalanobis_treshold"):
        ElevationMapperConfig.model_validate(
            {"fusion": {"mahalanobis_treshold": 2.0}}
        )  # typo is refused
    with pytest.raises(ValueError, match="resolution"):
        hybridtrav.ElevationMapper({"resolution": 0.3})  # 40 m is not a multiple of 0.3 m
    with pytest.raises(TypeError, match="config must be"):
        hybridtrav.ElevationMapper(42)


def test_kalman_fusion_by_hand():
    mapper = hybridtrav.ElevationMapper(small_config())
    mapper.integrate(below(1.0), SENSOR_AT)
    grid = mapper.map
    assert centre(grid, "elevation") == pytest.approx(1.0)
    assert centre(grid, "variance") == pytest.approx(0.01)
    assert centre(grid, "lower_bound") == pytest.approx(0.8)  # 1 - 2 * 0.1
    mapper.integrate(below(1.1), SENSOR_AT)
    grid = mapper.map
    assert centre(grid, "elevation") == pytest.approx(1.05)  # equal variances: the mean
    assert centre(grid, "variance") == pytest.approx(0.005)  # halved


def test_predict_adds_the_drift_to_the_variance():
    mapper = hybridtrav.ElevationMapper(small_config())
    cov = np.zeros((6, 6))
    mapper.integrate(below(1.0), SENSOR_AT, pose_covariance=cov)
    cov[2, 2] = 0.02
    mapper.predict(cov, stamp=1.0)
    assert centre(mapper.map, "variance") == pytest.approx(0.03)


def test_nan_rows_are_dropped_and_counted_or_refused():
    points = np.vstack([below(1.0), np.full((2, 3), np.nan, np.float32)])
    mapper = hybridtrav.ElevationMapper(small_config())
    stats = mapper.integrate(points, SENSOR_AT)
    assert stats["nonfinite_points"] == 2 and stats["accepted_points"] == 1
    strict = small_config()
    strict["preprocessing"]["drop_nonfinite"] = False
    mapper = hybridtrav.ElevationMapper(strict)
    with pytest.raises(ValueError, match="2 rows with NaN/inf"):
        mapper.integrate(points, SENSOR_AT)
    assert mapper.scan_count == 0 and np.isnan(mapper.map["elevation"]).all()


def test_bad_arguments_are_refused_and_leave_the_map_unchanged():
    mapper = hybridtrav.ElevationMapper(small_config())
    mapper.integrate(below(1.0), SENSOR_AT)
    before = {name: mapper.map[name].copy() for name in _core.ElevationMapper.layer_names}
    with pytest.raises(TypeError, match="dtype float32"):
        mapper.integrate(below(1.0).astype(np.float64), SENSOR_AT)
    with pytest.raises(ValueError, match=r"shape \(N, 3\)"):
        mapper.integrate(np.zeros((4, 2), np.float32), SENSOR_AT)
    with pytest.raises(ValueError, match="T_map_sensor must have shape"):
        mapper.integrate(below(1.0), np.eye(3))
    scaled = SENSOR_AT.copy()
    scaled[:3, :3] *= 1.1
    with pytest.raises(ValueError, match="rigid"):
        mapper.integrate(below(1.0), scaled)
    nan_pose = SENSOR_AT.copy()
    nan_pose[0, 3] = np.nan
    with pytest.raises(ValueError, match="finite"):
        mapper.integrate(below(1.0), nan_pose)
    with pytest.raises(ValueError, match="positive semi-definite"):
        mapper.integrate(below(1.0), SENSOR_AT, pose_covariance=-np.eye(6))
    with pytest.raises(ValueError, match="symmetric"):
        mapper.predict(np.triu(np.ones((6, 6))), stamp=0.0)
    with pytest.raises(TypeError, match="numeric"):
        mapper.integrate(below(1.0), [["a"] * 4] * 4)
    after = mapper.map
    for name, layer in before.items():
        np.testing.assert_array_equal(after[name], layer)
    assert mapper.scan_count == 1


def test_map_is_a_copy():
    mapper = hybridtrav.ElevationMapper(small_config())
    mapper.integrate(below(1.0), SENSOR_AT)
    grid = mapper.map
    grid["elevation"][:] = 7.0
    assert centre(mapper.map, "elevation") == pytest.approx(1.0)


def test_region_bounds_and_move_keeps_cells():
    mapper = hybridtrav.ElevationMapper(small_config())
    mapper.integrate(below(1.0), SENSOR_AT)
    row, col = mapper.map.index_of(0.05, 0.05)
    partial = mapper.snapshot(region=(0, 0, 1, 1))
    assert np.isnan(partial["lower_bound"][row, col])  # outside the region
    mapper.move_to(1.0, 0.0)  # two cells along x
    moved = mapper.map
    assert moved.index_of(0.05, 0.05) == (row, col - 2)
    assert centre(moved, "elevation") == np.float32(1.0)


def test_one_thread_integrates_while_another_reads():
    config = small_config()
    config["sensor"] = {"type": "perfect"}
    mapper = hybridtrav.ElevationMapper(config)
    xs, ys = np.meshgrid(np.arange(-1.75, 2.0, 0.5), np.arange(-1.75, 2.0, 0.5))
    points = np.stack([xs.ravel() - 0.05, ys.ravel() - 0.05, np.full(xs.size, -1.0)], 1).astype(
        np.float32
    )
    inconsistent = []

    def read() -> None:
        for _ in range(200):
            times = mapper.map["time"]
            known = times[~np.isnan(times)]
            if known.size and (known != known[0]).any():
                inconsistent.append(known)

    reader = threading.Thread(target=read)
    reader.start()
    for k in range(1, 201):
        mapper.integrate(points, SENSOR_AT, stamp=float(k))
    reader.join()
    assert not inconsistent
    assert np.nanmax(mapper.map["time"]) == 200.0


def test_real_rellis_scan_gives_a_consistent_map(rellis_sample_dir):
    """The real RELLIS-3D Ouster OS1-64 scan (no-returns are zero rows): counts add up, bounds are
    ordered, and the ground near the robot lies below the sensor."""
    scan = np.fromfile(rellis_sample_dir / "000104.bin", dtype=np.float32).reshape(-1, 4)
    points = np.ascontiguousarray(scan[:, :3])
    mapper = hybridtrav.ElevationMapper({"sensor": "ouster_os1_64"})
    stats = mapper.integrate(points, np.eye(4))
    assert stats["input_points"] == 131072
    counted = (
        stats["nonfinite_points"]
        + stats["range_rejected"]
        + stats["height_rejected"]
        + stats["outside_map"]
        + stats["accepted_points"]
    )
    assert counted == 131072
    no_return = int((np.abs(points).sum(1) == 0).sum())  # zero rows
    assert stats["range_rejected"] >= no_return
    grid = mapper.map
    known = ~np.isnan(grid["elevation"])
    assert known.sum() > 5000
    h, lo, hi = grid["elevation"][known], grid["lower_bound"][known], grid["upper_bound"][known]
    assert (grid["variance"][known] > 0).all()
    assert (lo <= h).all() and (h <= hi).all()
    fused = grid["fused_elevation"][known]
    assert (lo <= fused + 1e-6).all() and (fused <= hi + 1e-6).all()
    rows, cols = np.nonzero(known)
    xy = np.array([grid.position_of(int(r), int(c)) for r, c in zip(rows, cols)])
    near = np.hypot(xy[:, 0], xy[:, 1]) < 8.0
    assert -3.0 < float(np.median(h[near])) < 0.0  # the lidar is mounted above the ground


def test_voxel_downsampling_merges_points_of_one_voxel():
    config = small_config()
    config["preprocessing"]["voxel_size"] = 0.1
    mapper = hybridtrav.ElevationMapper(config)
    points = np.array([[0.01, 0.01, -1.0], [0.03, 0.02, -1.0], [0.6, 0.6, -1.0]], dtype=np.float32)
    stats = mapper.integrate(points, SENSOR_AT)
    assert stats["input_points"] == 3 and stats["accepted_points"] == 2

"""The bad-input table: every public entry point refuses broken input clearly and changes nothing.

Each row builds its own small object (``setup(tmp_path)`` returns ``(action, state)``), runs ``action``
under ``pytest.raises(type, match=fragment)`` and, where there is state (a map, a layer, an earlier
output file), checks that ``state()`` is bit-identical before and after. Inputs that are *accepted*
by policy (NaN points are dropped and counted, an empty cloud is a no-op, 5 M points work) are in
the tests after the table. The policy is in docs/reliability.md.
"""

from __future__ import annotations

import pickle
import types
import zipfile

import numpy as np
import pytest
import torch

from hybridtrav import CameraCalibration, ElevationMapper, Frame, GridMap, PinholeCamera
from hybridtrav import SemanticProjector
from hybridtrav._core import MapperConfig
from hybridtrav.config.loading import SettingsError
from hybridtrav.config.settings import load_pipeline_config
from hybridtrav.datasets.rellis3d import load_calibration, read_label_image, read_ouster_bin
from hybridtrav.datasets.rellis3d_sequence import _read_image
from hybridtrav.io.nav2 import read_nav2_map, write_nav2_map
from hybridtrav.io.npz import load_grid_npz, save_grid_npz
from hybridtrav.io.ros_image import image_to_numpy
from hybridtrav.io.ros_pointcloud import pointcloud2_to_points
from hybridtrav.mapping.elevation_mapper import ElevationMapperConfig
from hybridtrav.segmentation.checkpoint import load_checkpoint
from hybridtrav.segmentation.segmenter import TorchScriptSegmenter, check_image

E = np.eye(4)
SCALED = np.diag([2.0, 1.0, 1.0, 1.0])
NAN_T = np.eye(4)
NAN_T[0, 3] = np.nan
K = np.array([[100.0, 0.0, 80.0], [0.0, 100.0, 50.0], [0.0, 0.0, 1.0]])
GOOD_INFO = "100 100 80 50"
GOOD_TRANSFORMS = "os1_cloud_node-pylon_camera_node:\n  q: {w: 1, x: 0, y: 0, z: 0}\n  t: {x: 0, y: 0, z: 0}\n"


def ground(n: int = 400, seed: int = 0) -> np.ndarray:
    """A flat patch 1.5 m below the sensor, inside a 10 m map."""
    points = np.random.default_rng(seed).uniform(-4.0, 4.0, (n, 3)).astype(np.float32)
    points[:, 2] = -1.5
    return points


def mapper_with_scan() -> ElevationMapper:
    mapper = ElevationMapper({"length_x": 10, "length_y": 10, "resolution": 0.5})
    mapper.integrate(ground(), E)
    return mapper


def strict_mapper_row(call):
    """A mapper told not to drop non-finite points: they are refused instead."""
    def setup(_tmp):
        mapper = ElevationMapper({"length_x": 10, "length_y": 10, "resolution": 0.5,
                                  "preprocessing": {"drop_nonfinite": False}})
        mapper.integrate(ground(), E)
        return (lambda: call(mapper)), (lambda: map_state(mapper))
    return setup


def map_state(mapper: ElevationMapper):
    snap = mapper.map
    return mapper.scan_count, snap.center, {name: snap[name].tobytes() for name in snap.layers}


def grid_state(grid: GridMap):
    return grid.center, {name: grid[name].tobytes() for name in grid.layers}


def files_state(*paths):
    return [p.read_bytes() for p in paths]


# ---- row builders: each returns (action, state or None) ----
def mapper_row(call):
    def setup(_tmp):
        mapper = mapper_with_scan()
        return (lambda: call(mapper)), (lambda: map_state(mapper))
    return setup


def plain(call):
    return lambda _tmp: ((lambda: call()), None)


def grid_row(call):
    def setup(_tmp):
        grid = GridMap((4.0, 4.0), 1.0)
        grid.add_layer("a")
        grid["a"] = np.arange(16, dtype=np.float32).reshape(4, 4)
        return (lambda: call(grid)), (lambda: grid_state(grid))
    return setup


def projector_row(mask, T=E):
    def setup(_tmp):
        projector = SemanticProjector(PinholeCamera(K, 160, 100))
        mapper = mapper_with_scan()
        grid = mapper.map
        return (lambda: projector.update(grid, mask, T)), (lambda: grid_state(grid))
    return setup


def calibration_row(info=GOOD_INFO, transforms=GOOD_TRANSFORMS):
    def setup(tmp):
        (tmp / "camera_info.txt").write_text(info)
        (tmp / "transforms.yaml").write_text(transforms)
        return (lambda: load_calibration(tmp)), None
    return setup


def file_row(name, content, reader):
    def setup(tmp):
        path = tmp / name
        path.write_bytes(content)
        return (lambda: reader(path)), None
    return setup


def saved_output_row(write_bad):
    """An earlier output in place; a refused write must leave its bytes as they were."""
    def setup(tmp):
        grid = GridMap((4.0, 4.0), 1.0)
        grid.add_layer("fused_cost")
        grid["fused_cost"] = np.full((4, 4), 0.5, np.float32)
        paths = list(write_nav2_map(tmp / "map.yaml", grid)) + [save_grid_npz(tmp / "g.npz", grid)]
        return (lambda: write_bad(tmp, grid)), (lambda: files_state(*paths))
    return setup


def pointcloud(data: bytes, width=2, row_step=24, fields_count=1):
    fields = [types.SimpleNamespace(name=n, offset=4 * i, datatype=7, count=fields_count if n == "x" else 1)
              for i, n in enumerate("xyz")]
    return types.SimpleNamespace(height=1, width=width, point_step=12, row_step=row_step,
                                 is_bigendian=False, fields=fields, data=data)


def image_msg(data: bytes, encoding="rgb8", step=6):
    return types.SimpleNamespace(height=2, width=2, step=step, encoding=encoding,
                                 is_bigendian=False, data=data)


def pickled_model(tmp):
    path = tmp / "model.pt"
    path.write_bytes(pickle.dumps({"not": "a model"}))
    return path


def checkpoint_with_code(tmp):
    path = tmp / "ckpt.pt"
    torch.save({"model": {}, "evil": zipfile.ZipInfo("x")}, path)  # needs the full unpickler
    return path


def yaml_config(tmp, text):
    path = tmp / "config.yaml"
    path.write_text(text)
    return path


def config_core(resolution):
    core = MapperConfig()
    core.resolution = resolution
    core.validate()


ROWS = [
    # id, setup, exception, message fragment
    ("NaN points, drop_nonfinite off", strict_mapper_row(lambda m: m.integrate(np.vstack([ground(), [[np.nan, 0, -1.5]]]).astype(np.float32), E)), ValueError, "1 rows with NaN/inf"),
    ("inf points, drop_nonfinite off", strict_mapper_row(lambda m: m.integrate(np.vstack([ground(), [[np.inf, 0, -1.5]]]).astype(np.float32), E)), ValueError, "1 rows with NaN/inf"),
    ("points wrong shape", mapper_row(lambda m: m.integrate(np.zeros((5, 2), np.float32), E)), ValueError, r"shape \(N, 3\)"),
    ("points 1-D", mapper_row(lambda m: m.integrate(np.zeros(6, np.float32), E)), ValueError, r"shape \(N, 3\)"),
    ("points float64", mapper_row(lambda m: m.integrate(ground().astype(np.float64), E)), TypeError, "dtype float32"),
    ("points int32", mapper_row(lambda m: m.integrate(ground().astype(np.int32), E)), TypeError, "dtype float32"),
    ("points a list", mapper_row(lambda m: m.integrate([[1.0, 2.0, 3.0]], E)), TypeError, "numpy array"),
    ("transform not rigid", mapper_row(lambda m: m.integrate(ground(), SCALED)), ValueError, "T_map_sensor must be rigid"),
    ("transform NaN", mapper_row(lambda m: m.integrate(ground(), NAN_T)), ValueError, "T_map_sensor must be finite"),
    ("transform 3x3", mapper_row(lambda m: m.integrate(ground(), np.eye(3))), ValueError, r"T_map_sensor must have shape \(4, 4\)"),
    ("covariance not PSD", mapper_row(lambda m: m.integrate(ground(), E, -np.eye(6))), ValueError, "positive semi-definite"),
    ("covariance NaN", mapper_row(lambda m: m.integrate(ground(), E, np.full((6, 6), np.nan))), ValueError, "pose_covariance must be finite"),
    ("covariance asymmetric", mapper_row(lambda m: m.integrate(ground(), E, np.eye(6) + np.eye(6, k=1))), ValueError, "symmetric"),
    ("predict not PSD", mapper_row(lambda m: m.predict(-np.eye(6), 1.0)), ValueError, "positive semi-definite"),
    ("stamp NaN", mapper_row(lambda m: m.integrate(ground(), E, None, float("nan"))), ValueError, "stamp must be finite"),
    ("move_to NaN", mapper_row(lambda m: m.move_to(float("nan"), 0.0)), ValueError, "finite position"),
    ("move_to 1e300", mapper_row(lambda m: m.move_to(1e300, 0.0)), ValueError, "center must be finite"),
    ("mapper resolution 0", plain(lambda: ElevationMapper({"resolution": 0})), ValueError, "resolution"),
    ("mapper resolution < 0", plain(lambda: ElevationMapperConfig(resolution=-0.1)), ValueError, "resolution"),
    ("core config resolution 0", plain(lambda: config_core(0.0)), ValueError, "resolution"),
    ("grid resolution 0", plain(lambda: GridMap((10.0, 10.0), 0.0)), ValueError, "resolution must be a positive"),
    ("grid resolution < 0", plain(lambda: GridMap((10.0, 10.0), -1.0)), ValueError, "resolution must be a positive"),
    ("grid resolution NaN", plain(lambda: GridMap((10.0, 10.0), float("nan"))), ValueError, "resolution must be a positive"),
    ("grid length 0", plain(lambda: GridMap((0.0, 10.0), 0.1)), ValueError, "length along x"),
    ("grid centre NaN", plain(lambda: GridMap((10.0, 10.0), 0.5, (float("nan"), 0.0))), ValueError, "center must be finite"),
    ("layer wrong shape", grid_row(lambda g: g.__setitem__("a", np.zeros((3, 4), np.float32))), ValueError, r"layer 'a' must have shape \(4, 4\)"),
    ("layer float64", grid_row(lambda g: g.__setitem__("a", np.zeros((4, 4)))), TypeError, "dtype float32"),
    ("layer unknown", grid_row(lambda g: g.__setitem__("b", np.zeros((4, 4), np.float32))), KeyError, "no layer 'b'"),
    ("camera K 2x2", plain(lambda: PinholeCamera(np.eye(2), 160, 100)), ValueError, r"K must have shape \(3, 3\)"),
    ("camera K NaN", plain(lambda: PinholeCamera(np.full((3, 3), np.nan), 160, 100)), ValueError, "K must be finite"),
    ("camera size 0", plain(lambda: PinholeCamera(K, 0, 100)), ValueError, "size must be positive"),
    ("camera 3 distortion values", plain(lambda: PinholeCamera(K, 160, 100, np.zeros(3))), ValueError, "plumb-bob"),
    ("project wrong shape", plain(lambda: PinholeCamera(K, 160, 100).project(np.zeros((4, 2), np.float32))), ValueError, r"shape \(N, 3\)"),
    ("mask wrong size", projector_row(np.zeros((50, 80), np.uint8)), ValueError, "but the camera images are 160 x 100"),
    ("mask 4 channels", projector_row(np.zeros((100, 160, 4), np.uint8)), ValueError, r"\(H, W, 3\) uint8"),
    ("mask float", projector_row(np.zeros((100, 160), np.float32)), TypeError, "integer raw class ids"),
    ("projector transform not rigid", projector_row(np.zeros((100, 160), np.uint8), SCALED), ValueError, "rigid"),
    ("projector transform NaN", projector_row(np.zeros((100, 160), np.uint8), NAN_T), ValueError, "finite"),
    ("image 4 channels", plain(lambda: check_image(np.zeros((16, 16, 4), np.uint8))), ValueError, r"\(H, W, 3\)"),
    ("image grey", plain(lambda: check_image(np.zeros((16, 16), np.uint8))), ValueError, r"\(H, W, 3\)"),
    ("image float", plain(lambda: check_image(np.zeros((16, 16, 3), np.float32))), TypeError, "uint8"),
    ("frame image vs camera size", plain(lambda: Frame(E, 0.0, image=np.zeros((50, 80, 3), np.uint8), camera=CameraCalibration(K=K, distortion=np.zeros(5), T_camera_lidar=E, width=160, height=100))), ValueError, "80x50 but the camera calibration is for 160x100"),
    ("frame points float64", plain(lambda: Frame(E, 0.0, points=np.zeros((3, 3)))), TypeError, "Frame.points must be a float32"),
    ("frame pose not rigid", plain(lambda: Frame(SCALED, 0.0)), ValueError, "Frame.T_map_lidar must be a rigid"),
    ("frame covariance not PSD", plain(lambda: Frame(E, 0.0, pose_covariance=-np.eye(6))), ValueError, "positive semi-definite"),
    ("camera_info 3 numbers", calibration_row(info="100 100 80"), ValueError, "expected four numbers"),
    ("camera_info text", calibration_row(info="fx fy cx cy"), ValueError, "expected four numbers"),
    ("camera_info negative focal", calibration_row(info="-100 100 80 50"), ValueError, "focal lengths must be positive"),
    ("transforms.yaml not YAML", calibration_row(transforms="a: [1, 2"), ValueError, "not valid YAML"),
    ("transforms.yaml missing key", calibration_row(transforms="other: 1\n"), ValueError, "expected the key"),
    ("transforms.yaml bad quaternion", calibration_row(transforms=GOOD_TRANSFORMS.replace("w: 1", "w: 2")), ValueError, "unit norm"),
    ("transforms.yaml text number", calibration_row(transforms=GOOD_TRANSFORMS.replace("x: 0, y: 0, z: 0}\n", "x: a, y: 0, z: 0}\n")), ValueError, "needs numbers"),
    ("pipeline config not YAML", lambda tmp: ((lambda: load_pipeline_config(yaml_config(tmp, "a: [1"), use_environment=False)), None), SettingsError, "not valid YAML"),
    ("pipeline config a list", lambda tmp: ((lambda: load_pipeline_config(yaml_config(tmp, "- 1\n"), use_environment=False)), None), SettingsError, "must hold a mapping"),
    ("pipeline config unknown field", lambda tmp: ((lambda: load_pipeline_config(yaml_config(tmp, "nonsense: 1\n"), use_environment=False)), None), SettingsError, "nonsense"),
    ("mapper config a list", lambda tmp: ((lambda: ElevationMapperConfig.from_yaml(yaml_config(tmp, "- 1\n"))), None), ValueError, "must be a YAML mapping"),
    ("truncated .bin", file_row("scan.bin", b"\0" * 30, read_ouster_bin), ValueError, "not a multiple of 16"),
    ("corrupt PNG", file_row("label.png", b"\x89PNG\r\n\x1a\n" + b"\0" * 40, read_label_image), ValueError, "not a readable image"),
    ("corrupt JPEG", file_row("image.jpg", b"\xff\xd8\xff\xe0" + b"\x13" * 60, _read_image), ValueError, "not a readable image"),
    ("corrupt bag", file_row("run.bag", b"#ROSBAG V2.0\n" + bytes(range(256)), lambda p: __import__("hybridtrav.io.bag_reader", fromlist=["x"]).open_bag(p).__enter__()), ValueError, "cannot read bag"),
    ("npz random bytes", file_row("grid.npz", b"PK\x03\x04" + b"\x01" * 50, load_grid_npz), ValueError, "cannot read grid archive"),
    ("npz holding a pickle", file_row("grid.npz", pickle.dumps({"a": 1}), load_grid_npz), ValueError, "cannot read grid archive"),
    ("nav2 yaml not YAML", file_row("map.yaml", b"image: [", read_nav2_map), ValueError, "not valid YAML"),
    ("nav2 yaml text threshold", file_row("map.yaml", b"image: m.pgm\nresolution: 0.1\norigin: [0, 0, 0]\noccupied_thresh: high\nfree_thresh: 0.2\n", read_nav2_map), ValueError, "occupied_thresh"),
    ("nav2 yaml resolution 0", file_row("map.yaml", b"image: m.pgm\nresolution: 0\norigin: [0, 0, 0]\noccupied_thresh: 0.65\nfree_thresh: 0.2\n", read_nav2_map), ValueError, "resolution"),
    ("model is a pickle", lambda tmp: ((lambda: TorchScriptSegmenter(pickled_model(tmp))), None), ValueError, "not a TorchScript model"),
    ("model random bytes", file_row("model.pt", bytes(range(256)) * 4, TorchScriptSegmenter), ValueError, "not a TorchScript model"),
    ("model a torch.save dict", lambda tmp: ((lambda: TorchScriptSegmenter(checkpoint_with_code(tmp))), None), ValueError, "not a TorchScript model"),
    ("checkpoint needing full unpickler", lambda tmp: ((lambda: load_checkpoint(checkpoint_with_code(tmp))), None), ValueError, "weights-only"),
    ("PointCloud2 short data", plain(lambda: pointcloud2_to_points(pointcloud(b"\0" * 20))), ValueError, "expected height \\* row_step"),
    ("PointCloud2 x with count 2", plain(lambda: pointcloud2_to_points(pointcloud(b"\0" * 24, fields_count=2))), ValueError, "count > 1"),
    ("PointCloud2 row_step small", plain(lambda: pointcloud2_to_points(pointcloud(b"\0" * 24, row_step=12))), ValueError, "row_step 12 is smaller"),
    ("Image short data", plain(lambda: image_to_numpy(image_msg(b"\0" * 5))), ValueError, "expected height \\* step"),
    ("Image unknown encoding", plain(lambda: image_to_numpy(image_msg(b"\0" * 12, encoding="yuv9"))), ValueError, "unsupported image encoding"),
    ("nav2 write bad thresholds", saved_output_row(lambda tmp, g: write_nav2_map(tmp / "map.yaml", g, occupied_thresh=0.1, free_thresh=0.9)), ValueError, "thresh"),
    ("nav2 write unknown layer", saved_output_row(lambda tmp, g: write_nav2_map(tmp / "map.yaml", g, layer="nope")), KeyError, "no layer 'nope'"),
    ("npz write unknown layer", saved_output_row(lambda tmp, g: save_grid_npz(tmp / "g.npz", g, layers=["nope"])), KeyError, "no layer 'nope'"),
]


@pytest.mark.parametrize("setup, error, fragment", [r[1:] for r in ROWS], ids=[r[0] for r in ROWS])
def test_bad_input_is_refused_and_changes_nothing(tmp_path, setup, error, fragment):
    action, state = setup(tmp_path)
    before = state() if state else None
    with pytest.raises(error, match=fragment):
        action()
    if state:
        assert state() == before


def test_nonfinite_points_are_dropped_counted_and_change_nothing():
    mapper = mapper_with_scan()
    before = map_state(mapper)[1:]
    bad = np.array([[np.nan, 0, -1.5], [0, np.inf, -1.5], [1, 1, -np.inf]], np.float32)
    stats = mapper.integrate(bad, E)
    assert (stats["input_points"], stats["nonfinite_points"], stats["accepted_points"]) == (3, 3, 0)
    assert map_state(mapper)[1:] == before


def test_empty_cloud_is_a_no_op_on_the_cells():
    mapper = mapper_with_scan()
    before = map_state(mapper)[1:]
    assert mapper.integrate(np.zeros((0, 3), np.float32), E)["accepted_points"] == 0
    assert map_state(mapper)[1:] == before


def test_five_million_points_work():
    mapper = ElevationMapper({"length_x": 10, "length_y": 10, "resolution": 0.5})
    stats = mapper.integrate(ground(5_000_000), E)
    assert stats["accepted_points"] == 5_000_000
    assert np.allclose(np.nanmax(mapper.map["elevation"]), -1.5, atol=1e-5)

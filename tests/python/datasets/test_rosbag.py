"""Sensor bags into Frames: round trips, synchronisation, header stamps, topics, bad bags."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("rosbags")

from hybridtrav.datasets.rosbag import RosbagSequence, pair_by_stamp  # noqa: E402
from hybridtrav.io import ros_messages as rm  # noqa: E402
from hybridtrav.io.ros_types import factory_for  # noqa: E402
from hybridtrav.io.sensor_bag import SensorBagLayout, write_sensor_bag  # noqa: E402
from hybridtrav.pipeline.frame import CameraCalibration, Frame  # noqa: E402

K = np.array([[50.0, 0.0, 8.0], [0.0, 50.0, 6.0], [0.0, 0.0, 1.0]])
T_CAMERA_LIDAR = np.array([[0.0, -1.0, 0.0, 0.0], [0.0, 0.0, -1.0, 0.1], [1.0, 0.0, 0.0, -0.2], [0, 0, 0, 1.0]])
T_BODY_LIDAR = np.array([[1.0, 0.0, 0.0, 0.3], [0.0, 1.0, 0.0, 0.0], [0.0, 0.0, 1.0, 0.8], [0.0, 0.0, 0.0, 1.0]])


def pose(i: int) -> np.ndarray:
    yaw = 0.1 * i
    matrix = np.eye(4)
    matrix[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
    matrix[:3, 3] = [0.5 * i, 0.1 * i, 0.8]
    return matrix


def drive(n: int = 4, image_every: int = 1) -> list[Frame]:
    rng = np.random.default_rng(7)
    camera = CameraCalibration(
        K=K,
        distortion=np.array([-0.1, 0.01, 0.001, 0.002, 0.0]),
        width=16,
        height=12,
        T_camera_lidar=T_CAMERA_LIDAR,
    )
    covariance = np.diag([0.01, 0.02, 0.03, 0.001, 0.002, 0.003])
    frames = []
    for i in range(n):
        has_image = i % image_every == 0
        frames.append(
            Frame(
                T_map_lidar=pose(i),
                stamp=1000.0 + 0.1 * i,
                index=i,
                pose_covariance=covariance,
                points=rng.normal(size=(30, 3)).astype(np.float32),
                image=rng.integers(0, 256, (12, 16, 3), dtype=np.uint8) if has_image else None,
                camera=camera if has_image else None,
            )
        )
    return frames


def assert_same(expected: Frame, got: Frame, covariance: bool = True) -> None:
    np.testing.assert_array_equal(got.points, expected.points)
    np.testing.assert_allclose(got.T_map_lidar, expected.T_map_lidar, atol=1e-12)
    assert got.stamp == pytest.approx(expected.stamp, abs=1e-9)
    if expected.image is not None:
        np.testing.assert_array_equal(got.image, expected.image)
        np.testing.assert_allclose(got.camera.T_camera_lidar, T_CAMERA_LIDAR, atol=1e-12)
        np.testing.assert_array_equal(got.camera.K, K)
    if covariance:
        np.testing.assert_allclose(got.pose_covariance, expected.pose_covariance, atol=1e-15)


@pytest.mark.parametrize(
    "name, storage", [("drive.bag", None), ("drive_mcap", "mcap"), ("drive_db3", "sqlite3")]
)
def test_frames_roundtrip_through_every_bag_format(tmp_path, name, storage):
    frames = drive()
    path = write_sensor_bag(tmp_path / name, frames, T_body_lidar=T_BODY_LIDAR, storage=storage)
    sequence = RosbagSequence(path)
    assert (
        len(sequence) == 4 and sequence.map_frame == "map" and sequence.lidar_frame == "os1_lidar"
    )
    got = list(sequence)
    assert [f.index for f in got] == [0, 1, 2, 3]
    for expected, frame in zip(frames, got):
        assert_same(expected, frame)


def test_tf_pose_and_compressed_images(tmp_path):
    frames = drive()
    layout = SensorBagLayout(pose_as="tf", image_format="png")
    path = write_sensor_bag(tmp_path / "tf_drive", frames, layout, T_body_lidar=T_BODY_LIDAR)
    sequence = RosbagSequence(path)
    assert sequence.selected.pose is None and sequence.selected.image.endswith("/compressed")
    for expected, frame in zip(frames, sequence):
        assert_same(expected, frame, covariance=False)
        assert frame.pose_covariance is None


def test_a_ros2_storage_file_path_opens_its_folder(tmp_path):
    path = write_sensor_bag(tmp_path / "d", drive(2))
    assert len(list(RosbagSequence(path / "d.mcap"))) == 2


def test_pairing_rules():
    # Clouds at 0.0, 0.1, 0.2; images at 0.02, 0.09 and 0.5 (too far from any cloud).
    plan = pair_by_stamp([0.0, 0.1, 0.2], [0.02, 0.09, 0.5], tolerance=0.05)
    assert [(p.stamp, p.cloud, p.image) for p in plan] == [
        (0.0, 0, 0),
        (0.1, 1, 1),
        (0.2, 2, None),
        (0.5, None, 2),
    ]
    # Two clouds want the same image: the nearer one gets it.
    plan = pair_by_stamp([0.0, 0.03], [0.02], tolerance=0.05)
    assert [(p.cloud, p.image) for p in plan] == [(0, None), (1, 0)]


def test_missing_images_and_header_stamps_not_record_time(tmp_path):
    # Hand-built bag: record times are 5 s after the header stamps, and the image comes late.
    factory = factory_for(True)
    store = factory.typestore
    from rosbags.rosbag1 import Writer

    path = tmp_path / "late.bag"
    with Writer(path) as writer:

        def put(topic, message, record):
            if topic not in connections:
                connections[topic] = writer.add_connection(
                    topic, message.__msgtype__, typestore=store
                )
            writer.write(
                connections[topic],
                int(record * 1e9),
                store.serialize_ros1(message, message.__msgtype__),
            )

        connections: dict = {}
        for i, stamp in enumerate([10.0, 10.1, 10.2]):
            body = rm.StampedTransform("odom", "base_link", stamp, pose(i))
            put("/odom", rm.odometry_message(factory, body, np.eye(6) * 0.01), stamp + 5.0)
            cloud = rm.points_to_pointcloud2(
                factory, np.full((2, 3), float(i), np.float32), "base_link", stamp
            )
            put("/points", cloud, stamp + 5.0)
        image = rm.numpy_to_image(factory, np.zeros((2, 3, 3), np.uint8), "rgb8", "cam", 10.11)
        put("/image", image, 20.0)
    frames = list(RosbagSequence(path, sync_tolerance=0.02))
    assert [f.stamp for f in frames] == pytest.approx([10.0, 10.1, 10.2])
    assert [f.image is not None for f in frames] == [False, True, False]
    assert frames[1].camera is None  # the bag has no CameraInfo
    np.testing.assert_allclose(frames[2].T_map_lidar, pose(2), atol=1e-12)
    np.testing.assert_array_equal(frames[2].points, np.full((2, 3), 2.0, np.float32))


def test_frames_before_the_first_pose_are_skipped(tmp_path, caplog):
    frames = drive(3)
    path = write_sensor_bag(tmp_path / "d.bag", frames, T_body_lidar=T_BODY_LIDAR)
    sequence = RosbagSequence(path, tf_tolerance=0.0)
    sequence._contents.buffer._edges["base_link"].stamps[0] = (
        1000.05  # pretend odometry starts late
    )
    got = list(sequence)
    assert [f.stamp for f in got] == pytest.approx([1000.1, 1000.2]) and sequence.skipped == 1
    assert "skipping the frame at t=1000.000000" in caplog.text


def test_topic_errors_list_the_bags_topics(tmp_path):
    path = write_sensor_bag(tmp_path / "d.bag", drive(2))
    with pytest.raises(
        KeyError,
        match=r"(?s)no topic '/velodyne_points'.*"
        r"/os1_cloud_node/points \(sensor_msgs/msg/PointCloud2\)",
    ):
        RosbagSequence(path, cloud_topic="/velodyne_points")
    with pytest.raises(ValueError, match="has type sensor_msgs/msg/Image, expected"):
        RosbagSequence(path, cloud_topic="/pylon_camera_node/image_raw")
    with pytest.raises(ValueError, match="no PointCloud2, Image or CompressedImage topic"):
        RosbagSequence(path, cloud_topic="", image_topic="")
    only_images = RosbagSequence(path, cloud_topic="")
    assert [f.points is None and f.image is not None for f in only_images] == [True, True]


def test_ambiguous_topics_must_be_chosen(tmp_path):
    factory = factory_for(False)
    store = factory.typestore
    from rosbags.rosbag2 import Writer

    path = tmp_path / "two_clouds"
    with Writer(path, version=9) as writer:
        for topic in ("/a/points", "/b/points"):
            conn = writer.add_connection(topic, "sensor_msgs/msg/PointCloud2", typestore=store)
            cloud = rm.points_to_pointcloud2(factory, np.zeros((1, 3), np.float32), "lidar", 1.0)
            writer.write(conn, 1, store.serialize_cdr(cloud, cloud.__msgtype__))
        tf = rm.transforms_to_tf_message(
            factory, [rm.StampedTransform("map", "lidar", 1.0, np.eye(4))]
        )
        conn = writer.add_connection("/tf", "tf2_msgs/msg/TFMessage", typestore=store)
        writer.write(conn, 1, store.serialize_cdr(tf, tf.__msgtype__))
    with pytest.raises(
        ValueError, match=r"several topics for cloud_topic \(\['/a/points', '/b/points'\]\)"
    ):
        RosbagSequence(path)
    (frame,) = RosbagSequence(path, cloud_topic="/b/points")
    assert frame.points.shape == (1, 3) and frame.pose_covariance is None


def test_missing_and_corrupt_bags(tmp_path):
    with pytest.raises(FileNotFoundError, match="no bag at"):
        RosbagSequence(tmp_path / "absent.bag")
    (tmp_path / "junk.bag").write_bytes(b"#ROSBAG V2.0\n" + b"\x00" * 64)
    with pytest.raises(ValueError, match="cannot read bag"):
        RosbagSequence(tmp_path / "junk.bag")
    for name, storage, file_name in [
        ("d.bag", None, ""),
        ("m", "mcap", "m.mcap"),
        ("s", "sqlite3", "s.db3"),
    ]:
        path = write_sensor_bag(tmp_path / name, drive(2), storage=storage)
        damaged = path / file_name if file_name else path
        data = damaged.read_bytes()
        damaged.write_bytes(data[: len(data) // 3])
        with pytest.raises(ValueError, match="cannot read bag"):
            list(RosbagSequence(path))


def test_failed_sensor_bag_leaves_earlier_bag_intact(tmp_path):
    path = write_sensor_bag(tmp_path / "d", drive(2))
    before = {p.name: p.read_bytes() for p in path.iterdir()}

    def frames_then_failure():
        yield from drive(2)
        raise RuntimeError("source broke")

    with pytest.raises(RuntimeError, match="source broke"):
        write_sensor_bag(tmp_path / "d", frames_then_failure())
    assert {p.name: p.read_bytes() for p in path.iterdir()} == before
    assert [p.name for p in tmp_path.iterdir()] == ["d"]
    with pytest.raises(ValueError, match="ends in .bag"):
        write_sensor_bag(tmp_path / "x.bag", drive(1), storage="mcap")


def test_image_only_frames_use_the_body_pose(tmp_path):
    frames = drive(2)
    path = write_sensor_bag(tmp_path / "d.bag", frames, T_body_lidar=T_BODY_LIDAR)
    got = list(RosbagSequence(path, cloud_topic=""))
    for expected, frame in zip(frames, got):
        T_map_body = expected.T_map_lidar @ np.linalg.inv(T_BODY_LIDAR)
        np.testing.assert_allclose(frame.T_map_lidar, T_map_body, atol=1e-12)
        np.testing.assert_allclose(
            frame.camera.T_camera_lidar, T_CAMERA_LIDAR @ np.linalg.inv(T_BODY_LIDAR), atol=1e-12
        )


def test_pose_with_covariance_stamped_names_its_body_frame(tmp_path):
    factory = factory_for(False)
    store = factory.typestore
    from rosbags.rosbag2 import Writer

    body_cov = np.diag([0.04, 0.04, 0.01, 0.001, 0.001, 0.01])
    lever = np.eye(4)
    lever[0, 3] = 1.0  # the LIDAR is 1 m ahead of the body
    path = tmp_path / "pwcs"
    with Writer(path, version=9) as writer:
        connections: dict = {}

        def put(topic, message, stamp):
            if topic not in connections:
                connections[topic] = writer.add_connection(
                    topic, message.__msgtype__, typestore=store
                )
            writer.write(
                connections[topic],
                int(stamp * 1e9),
                store.serialize_cdr(message, message.__msgtype__),
            )

        static = rm.StampedTransform("robot", "lidar", 0.0, lever)
        put("/tf_static", rm.transforms_to_tf_message(factory, [static]), 0.0)
        for i, stamp in enumerate([1.0, 1.1]):
            pose_msg = factory.make(
                "geometry_msgs/msg/PoseWithCovarianceStamped",
                header=rm.make_header(factory, "world", stamp),
                pose=factory.make(
                    "geometry_msgs/msg/PoseWithCovariance",
                    pose=rm.matrix_to_pose(factory, pose(i)),
                    covariance=body_cov.reshape(-1).copy(),
                ),
            )
            put("/pose", pose_msg, stamp)
            cloud = rm.points_to_pointcloud2(factory, np.zeros((1, 3), np.float32), "lidar", stamp)
            put("/points", cloud, stamp)
    sequence = RosbagSequence(path, body_frame="robot")
    assert sequence.map_frame == "world"
    first = next(iter(sequence))
    np.testing.assert_allclose(first.T_map_lidar, pose(0) @ lever, atol=1e-12)
    # A point 1 m ahead: yaw (variance 0.01) moves it along +y, pitch (0.001) along -z.
    expected = body_cov.copy()
    expected[1, 1] += 0.01
    expected[1, 5] = expected[5, 1] = 0.01
    expected[2, 2] += 0.001
    expected[2, 4] = expected[4, 2] = -0.001
    np.testing.assert_allclose(first.pose_covariance, expected, atol=1e-15)

"""PointCloud2, Image, CompressedImage and CameraInfo conversions, on ROS 1 and ROS 2 messages."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

pytest.importorskip("rosbags")  # the `bags` extra: message classes for building test messages

from hybridtrav.io import ros_messages as rm  # noqa: E402
from hybridtrav.io.ros_types import factory_for  # noqa: E402
from ros_roundtrip import roundtrip  # noqa: E402


@pytest.fixture(params=[True, False], ids=["ros1", "ros2"])
def factory(request):
    return factory_for(request.param)


def test_pointcloud_roundtrip_keeps_values_and_drops_nan(factory):
    xyz = np.array(
        [[1.5, -2.0, 3.25], [np.nan, 0.0, 0.0], [4.0, 5.0, np.inf], [7.0, 8.0, 9.0]], np.float32
    )
    intensity = np.array([10.0, 20.0, 30.0, 40.0], np.float32)
    time = np.array([0.0, 0.025, 0.05, 0.075])
    message = roundtrip(
        factory, rm.points_to_pointcloud2(factory, xyz, "os1", 12.5, intensity, time)
    )
    assert (
        message.point_step == 24
        and message.header.frame_id == "os1"
        and rm.header_stamp(message) == 12.5
    )
    cloud = rm.pointcloud2_to_points(message)
    np.testing.assert_array_equal(cloud.xyz, [[1.5, -2.0, 3.25], [7.0, 8.0, 9.0]])
    assert cloud.xyz.dtype == np.float32 and cloud.xyz.flags.c_contiguous
    np.testing.assert_array_equal(cloud.intensity, [10.0, 40.0])
    np.testing.assert_array_equal(cloud.time, [0.0, 0.075])
    assert cloud.time_field == "time"


def _field(name, offset, datatype, count=1):
    return SimpleNamespace(name=name, offset=offset, datatype=datatype, count=count)


def test_pointcloud_with_padding_big_endian_and_row_step():
    # 2 rows x 2 points; point = big-endian float64 x, y, z + uint16 ring + 6 pad bytes (32 bytes),
    # and each row carries 8 extra padding bytes (row_step 72).
    points = np.zeros(
        4,
        dtype=np.dtype(
            {
                "names": ["x", "y", "z", "ring"],
                "formats": [">f8", ">f8", ">f8", ">u2"],
                "offsets": [0, 8, 16, 24],
                "itemsize": 32,
            }
        ),
    )
    points["x"], points["y"], points["z"], points["ring"] = (
        [1, 2, 3, 4],
        [5, 6, 7, 8],
        [9, 10, 11, 12],
        [0, 1, 2, 3],
    )
    rows = points.tobytes()
    data = rows[:64] + b"\xff" * 8 + rows[64:] + b"\xff" * 8
    message = SimpleNamespace(
        height=2,
        width=2,
        point_step=32,
        row_step=72,
        is_bigendian=True,
        data=data,
        fields=[_field("x", 0, 8), _field("y", 8, 8), _field("z", 16, 8), _field("ring", 24, 4)],
    )
    structured = rm.pointcloud2_to_structured(message)
    np.testing.assert_array_equal(structured["ring"], [0, 1, 2, 3])
    np.testing.assert_array_equal(
        rm.pointcloud2_to_points(message).xyz, [[1, 5, 9], [2, 6, 10], [3, 7, 11], [4, 8, 12]]
    )


def test_pointcloud_refusals():
    fields = [_field("x", 0, 7), _field("y", 4, 7)]
    message = SimpleNamespace(
        height=1,
        width=1,
        point_step=8,
        row_step=8,
        is_bigendian=False,
        data=bytes(8),
        fields=fields,
    )
    with pytest.raises(ValueError, match=r"no field\(s\) \['z'\]"):
        rm.pointcloud2_to_points(message)
    message.row_step, message.data = 8, bytes(4)
    with pytest.raises(ValueError, match="4 bytes, expected"):
        rm.pointcloud2_to_points(message)
    message.fields = [_field("x", 0, 99)]
    with pytest.raises(ValueError, match="unknown datatype 99"):
        rm.pointcloud2_to_points(message)


@pytest.mark.parametrize(
    "encoding, dtype, shape",
    [
        ("rgb8", np.uint8, (3, 4, 3)),
        ("bgr8", np.uint8, (3, 4, 3)),
        ("mono8", np.uint8, (3, 4)),
        ("16UC1", np.uint16, (3, 4)),
        ("32FC1", np.float32, (3, 4)),
    ],
)
def test_image_roundtrip(factory, encoding, dtype, shape):
    pixels = (np.arange(np.prod(shape)) * 7 + 1).astype(dtype).reshape(shape)
    message = roundtrip(factory, rm.numpy_to_image(factory, pixels, encoding, "cam", 3.0))
    out = rm.image_to_numpy(message)
    assert out.dtype == dtype and out.shape == shape
    np.testing.assert_array_equal(out, pixels)


def test_image_to_rgb_orders_channels():
    bgr = SimpleNamespace(
        encoding="bgr8", height=1, width=2, step=6, is_bigendian=0, data=bytes([1, 2, 3, 4, 5, 6])
    )
    np.testing.assert_array_equal(rm.image_to_rgb(bgr), [[[3, 2, 1], [6, 5, 4]]])
    mono = SimpleNamespace(
        encoding="mono8", height=1, width=2, step=2, is_bigendian=0, data=bytes([9, 8])
    )
    np.testing.assert_array_equal(rm.image_to_rgb(mono), [[[9, 9, 9], [8, 8, 8]]])
    depth = SimpleNamespace(
        encoding="16UC1", height=1, width=1, step=2, is_bigendian=0, data=bytes(2)
    )
    with pytest.raises(ValueError, match="not a colour image"):
        rm.image_to_rgb(depth)


def test_image_row_padding_and_big_endian():
    # 2 x 2 16UC1, big-endian, each row padded from 4 to 6 bytes.
    data = bytes([0x01, 0x02, 0x00, 0x03, 0xEE, 0xEE, 0x10, 0x00, 0xFF, 0xFF, 0xEE, 0xEE])
    message = SimpleNamespace(
        encoding="16UC1", height=2, width=2, step=6, is_bigendian=1, data=data
    )
    np.testing.assert_array_equal(rm.image_to_numpy(message), [[0x0102, 0x0003], [0x1000, 0xFFFF]])
    message.step = 3
    with pytest.raises(ValueError, match="step 3 is smaller"):
        rm.image_to_numpy(message)
    message.encoding = "yuv422"
    with pytest.raises(ValueError, match="unsupported image encoding 'yuv422'"):
        rm.image_to_numpy(message)


def test_compressed_image_png_is_exact_and_garbage_is_refused(factory):
    rgb = np.arange(5 * 7 * 3, dtype=np.uint8).reshape(5, 7, 3)
    message = roundtrip(factory, rm.rgb_to_compressed_image(factory, rgb, "cam", 1.0, "png"))
    np.testing.assert_array_equal(rm.compressed_image_to_rgb(message), rgb)
    bad = SimpleNamespace(format="jpeg", data=np.frombuffer(b"not an image", np.uint8))
    with pytest.raises(ValueError, match="cannot decode CompressedImage"):
        rm.compressed_image_to_rgb(bad)


def test_camera_info_roundtrip_ros1_and_ros2_field_names(factory):
    K = np.array([[1000.0, 0.0, 960.0], [0.0, 990.0, 600.0], [0.0, 0.0, 1.0]])
    distortion = np.array([-0.134313, -0.025905, 0.002181, 0.00084, 0.0])
    message = roundtrip(
        factory, rm.camera_info_message(factory, K, distortion, 1920, 1200, "cam", 2.0)
    )
    assert hasattr(message, "K" if factory.ros1 else "k")
    intrinsics = rm.camera_info_to_intrinsics(message)
    np.testing.assert_array_equal(intrinsics.K, K)
    np.testing.assert_array_equal(intrinsics.distortion, distortion)
    assert (intrinsics.width, intrinsics.height, intrinsics.frame_id) == (1920, 1200, "cam")
    calibration = rm.camera_info_to_calibration(message, np.eye(4))
    assert calibration.width == 1920 and calibration.K[1, 1] == 990.0


def test_camera_info_refusals():
    base = dict(
        k=[0.0] * 9,
        d=[],
        distortion_model="plumb_bob",
        width=4,
        height=3,
        header=SimpleNamespace(frame_id="c"),
        binning_x=0,
        binning_y=0,
    )
    with pytest.raises(ValueError, match="not calibrated"):
        rm.camera_info_to_intrinsics(SimpleNamespace(**base))
    fisheye = dict(
        base, k=[1, 0, 2, 0, 1, 2, 0, 0, 1], d=[0.1, 0, 0, 0], distortion_model="equidistant"
    )
    with pytest.raises(ValueError, match="'equidistant' is not supported"):
        rm.camera_info_to_intrinsics(SimpleNamespace(**fisheye))
    rational = dict(fisheye, d=[0.1, 0, 0, 0, 0, 0.5, 0, 0], distortion_model="rational_polynomial")
    with pytest.raises(ValueError, match="k4..k6"):
        rm.camera_info_to_intrinsics(SimpleNamespace(**rational))
    no_distortion = rm.camera_info_to_intrinsics(SimpleNamespace(**dict(fisheye, d=[])))
    np.testing.assert_array_equal(no_distortion.distortion, np.zeros(5))


def test_rospy_style_stamps_and_bytes():
    # rospy messages: stamps with secs/nsecs and byte fields as `bytes`.
    header = SimpleNamespace(stamp=SimpleNamespace(secs=5, nsecs=250_000_000), frame_id="/cam")
    message = SimpleNamespace(
        header=header,
        encoding="mono8",
        height=1,
        width=3,
        step=3,
        is_bigendian=0,
        data=b"\x01\x02\x03",
    )
    assert rm.header_stamp(message) == 5.25
    np.testing.assert_array_equal(rm.image_to_numpy(message), [[1, 2, 3]])
    with pytest.raises(TypeError, match="not a ROS time stamp"):
        rm.stamp_to_seconds(SimpleNamespace(seconds=1))

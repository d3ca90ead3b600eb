"""Image, CompressedImage and CameraInfo <-> numpy and hybridtrav's CameraCalibration.

Images come back as (H, W) or (H, W, C) arrays in native byte order without row padding; colour
images as (H, W, 3) uint8 RGB. CameraInfo is read with ROS 1 (K, D) or ROS 2 (k, d) field names.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from hybridtrav.io.ros_common import MessageFactory, byte_array, field, make_header
from hybridtrav.pipeline.frame import CameraCalibration

# Image encoding -> (numpy type code, channels)
IMAGE_ENCODINGS = {
    "rgb8": ("u1", 3),
    "bgr8": ("u1", 3),
    "rgba8": ("u1", 4),
    "bgra8": ("u1", 4),
    "mono8": ("u1", 1),
    "8UC1": ("u1", 1),
    "mono16": ("u2", 1),
    "16UC1": ("u2", 1),
    "16SC1": ("i2", 1),
    "32SC1": ("i4", 1),
    "32FC1": ("f4", 1),
    "64FC1": ("f8", 1),
}


def image_to_numpy(message: Any) -> np.ndarray:
    """Pixels of a sensor_msgs/Image as (H, W) or (H, W, C), channel order as in its encoding."""
    encoding = message.encoding
    if encoding not in IMAGE_ENCODINGS:
        raise ValueError(
            f"unsupported image encoding {encoding!r}; supported: {sorted(IMAGE_ENCODINGS)}"
        )
    code, channels = IMAGE_ENCODINGS[encoding]
    dtype = np.dtype((">" if message.is_bigendian else "<") + code)
    height, width, step = int(message.height), int(message.width), int(message.step)
    row_bytes = width * channels * dtype.itemsize
    if step < row_bytes:
        raise ValueError(f"Image step {step} is smaller than width * bytes per pixel = {row_bytes}")
    data = byte_array(message.data, "Image.data")
    if data.size < height * step:
        raise ValueError(
            f"Image data has {data.size} bytes, expected height * step = {height * step}"
        )
    rows = np.ascontiguousarray(data[: height * step].reshape(height, step)[:, :row_bytes])
    pixels = rows.view(dtype).astype(dtype.newbyteorder("="))
    return (
        pixels.reshape(height, width) if channels == 1 else pixels.reshape(height, width, channels)
    )


def image_to_rgb(message: Any) -> np.ndarray:
    """(H, W, 3) uint8 RGB of an rgb8/bgr8/rgba8/bgra8/mono8 Image (mono repeated 3 times)."""
    pixels = image_to_numpy(message)
    converters = {
        "rgb8": lambda p: p,
        "bgr8": lambda p: p[..., ::-1],
        "rgba8": lambda p: p[..., :3],
        "bgra8": lambda p: p[..., 2::-1],
        "mono8": lambda p: np.repeat(p[..., None], 3, axis=2),
        "8UC1": lambda p: np.repeat(p[..., None], 3, axis=2),
    }
    if message.encoding not in converters:
        raise ValueError(
            f"image encoding {message.encoding!r} is not a colour image; "
            f"expected one of {sorted(converters)}"
        )
    return np.ascontiguousarray(converters[message.encoding](pixels))


def numpy_to_image(
    factory: MessageFactory, pixels: np.ndarray, encoding: str, frame_id: str, stamp: float
) -> Any:
    """A little-endian, unpadded sensor_msgs/Image of `pixels` in `encoding`."""
    if encoding not in IMAGE_ENCODINGS:
        raise ValueError(
            f"unsupported image encoding {encoding!r}; supported: {sorted(IMAGE_ENCODINGS)}"
        )
    code, channels = IMAGE_ENCODINGS[encoding]
    pixels = np.asarray(pixels)
    expected_ndim = 2 if channels == 1 else 3
    if (
        pixels.ndim != expected_ndim
        or (channels > 1 and pixels.shape[2] != channels)
        or pixels.dtype != np.dtype(code)
    ):
        raise ValueError(
            f"encoding {encoding} needs {'(H, W)' if channels == 1 else f'(H, W, {channels})'} "
            f"{np.dtype(code)}, "
            f"got {pixels.shape} {pixels.dtype}"
        )
    little = np.ascontiguousarray(pixels.astype(np.dtype("<" + code)))
    return factory.make(
        "sensor_msgs/msg/Image",
        header=make_header(factory, frame_id, stamp),
        height=pixels.shape[0],
        width=pixels.shape[1],
        encoding=encoding,
        is_bigendian=0,
        step=pixels.shape[1] * channels * little.dtype.itemsize,
        data=np.frombuffer(little.tobytes(), np.uint8).copy(),
    )


def compressed_image_to_rgb(message: Any) -> np.ndarray:
    """(H, W, 3) uint8 RGB of a sensor_msgs/CompressedImage (JPEG, PNG, ...; decoded by OpenCV)."""
    import cv2

    data = byte_array(message.data, "CompressedImage.data")
    decoded = cv2.imdecode(data, cv2.IMREAD_UNCHANGED) if data.size else None
    if decoded is None:
        raise ValueError(
            f"cannot decode CompressedImage (format {message.format!r}, {data.size} bytes)"
        )
    if decoded.dtype != np.uint8:
        raise ValueError(
            f"CompressedImage holds {decoded.dtype} pixels (depth?), expected an 8-bit colour image"
        )
    if decoded.ndim == 2:
        return np.ascontiguousarray(np.repeat(decoded[..., None], 3, axis=2))
    code = cv2.COLOR_BGRA2RGB if decoded.shape[2] == 4 else cv2.COLOR_BGR2RGB
    return np.ascontiguousarray(cv2.cvtColor(decoded, code))


def rgb_to_compressed_image(
    factory: MessageFactory, rgb: np.ndarray, frame_id: str, stamp: float, fmt: str = "png"
) -> Any:
    """A sensor_msgs/CompressedImage of (H, W, 3) uint8 RGB ('png', lossless, or 'jpeg')."""
    import cv2

    if fmt not in ("png", "jpeg"):
        raise ValueError(f"fmt must be 'png' or 'jpeg', got {fmt!r}")
    ok, encoded = cv2.imencode(
        "." + ("jpg" if fmt == "jpeg" else fmt), np.ascontiguousarray(np.asarray(rgb)[..., ::-1])
    )
    if not ok:
        raise ValueError("OpenCV could not encode the image")
    return factory.make(
        "sensor_msgs/msg/CompressedImage",
        header=make_header(factory, frame_id, stamp),
        format=f"rgb8; {fmt} compressed bgr8",
        data=encoded.reshape(-1),
    )


class CameraIntrinsics(NamedTuple):
    """Pinhole intrinsics of a CameraInfo: K (3x3), plumb-bob distortion (5,), size, frame."""

    K: np.ndarray
    distortion: np.ndarray
    width: int
    height: int
    frame_id: str


def camera_info_to_intrinsics(message: Any) -> CameraIntrinsics:
    """K, distortion (k1, k2, p1, p2, k3), width, height of a CameraInfo (ROS 1 or ROS 2)."""
    K = np.asarray(field(message, "k", "K"), dtype=np.float64).reshape(3, 3).copy()
    d = np.asarray(field(message, "d", "D"), dtype=np.float64).reshape(-1)
    model = message.distortion_model
    if model not in ("plumb_bob", "rational_polynomial", "") and np.any(d != 0):
        raise ValueError(f"camera distortion model {model!r} is not supported; use plumb_bob")
    if d.size > 5 and np.any(d[5:] != 0):
        raise ValueError(
            f"camera has {d.size} distortion coefficients with k4..k6 set; "
            "only plumb_bob (5) is supported"
        )
    if int(getattr(message, "binning_x", 0)) > 1 or int(getattr(message, "binning_y", 0)) > 1:
        raise ValueError("CameraInfo with binning > 1 is not supported")
    distortion = np.zeros(5)
    distortion[: min(d.size, 5)] = d[:5]
    if not np.any(K):
        raise ValueError("CameraInfo K is all zeros: the camera is not calibrated")
    return CameraIntrinsics(
        K, distortion, int(message.width), int(message.height), message.header.frame_id.lstrip("/")
    )


def camera_info_to_calibration(message: Any, T_camera_lidar: np.ndarray) -> CameraCalibration:
    """hybridtrav's CameraCalibration from a CameraInfo and the LIDAR -> camera transform."""
    K, distortion, width, height, _ = camera_info_to_intrinsics(message)
    return CameraCalibration(
        K=K, distortion=distortion, width=width, height=height, T_camera_lidar=T_camera_lidar
    )


def camera_info_message(
    factory: MessageFactory,
    K: np.ndarray,
    distortion: np.ndarray,
    width: int,
    height: int,
    frame_id: str,
    stamp: float,
) -> Any:
    """A plumb_bob CameraInfo (R = identity, P = [K | 0], full-image ROI, no binning)."""
    K = np.asarray(K, dtype=np.float64).reshape(3, 3)
    P = np.hstack([K, np.zeros((3, 1))])
    names = ("D", "K", "R", "P") if factory.ros1 else ("d", "k", "r", "p")
    arrays = (
        np.asarray(distortion, np.float64).reshape(-1).copy(),
        K.reshape(-1).copy(),
        np.eye(3).reshape(-1),
        P.reshape(-1),
    )
    roi = factory.make(
        "sensor_msgs/msg/RegionOfInterest",
        x_offset=0,
        y_offset=0,
        height=0,
        width=0,
        do_rectify=False,
    )
    return factory.make(
        "sensor_msgs/msg/CameraInfo",
        header=make_header(factory, frame_id, stamp),
        height=height,
        width=width,
        distortion_model="plumb_bob",
        binning_x=0,
        binning_y=0,
        roi=roi,
        **dict(zip(names, arrays)),
    )

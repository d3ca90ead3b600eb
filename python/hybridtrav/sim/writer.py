"""Write a simulated sequence in the RELLIS-3D folder layout, every file atomically (temp + rename).

Layout under the output folder (RELLIS-3D names; see ``docs/sim.md`` for the extra files)::

    pylon_camera_node/frameNNNNNN-<sec>_<msec>.jpg        camera image (RGB JPEG)
    pylon_camera_node_label_id/frameNNNNNN-<sec>_<msec>.png  label image, uint8 raw class ids
    os1_cloud_node_kitti_bin/NNNNNN.bin                    OS1-64 scan, (131072, 4) float32 x y z i
    os1_cloud_node_semantickitti_label_id/NNNNNN.label     uint32 per point, low 16 bits raw class id
    vel_cloud_node_kitti_bin/NNNNNN.bin (+ ..._label_id)   VLP-32C scan, returns only (optional)
    poses.txt        KITTI: 12 floats per line, row-major 3x4 T_world_lidar
    camera_info.txt  "fx fy cx cy";  transforms.yaml  camera pose in the LIDAR frame (q w,x,y,z; t)
    times.txt, poses_body.txt, odometry.txt, ground_truth.npz, sim_meta.yaml
"""

from __future__ import annotations

import io
import os
import zipfile
from pathlib import Path

import cv2
import numpy as np
import yaml

from hybridtrav.sim.geometry import quaternion_from_rotation

CAMERA_DIR = "pylon_camera_node"
LABEL_DIR = "pylon_camera_node_label_id"
OS1_DIR = "os1_cloud_node_kitti_bin"
OS1_LABEL_DIR = "os1_cloud_node_semantickitti_label_id"
VEL_DIR = "vel_cloud_node_kitti_bin"
VEL_LABEL_DIR = "vel_cloud_node_semantickitti_label_id"


def atomic_write(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in the same folder and a rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        with open(tmp, "wb") as f:
            f.write(data)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def frame_stem(index: int, stamp: float) -> str:
    """RELLIS-3D image stem ``frameNNNNNN-<sec>_<msec>`` for frame ``index`` at time ``stamp`` (s)."""
    msec_total = round(stamp * 1000.0)
    return f"frame{index:06d}-{msec_total // 1000}_{msec_total % 1000:03d}"


def encode_image(rgb: np.ndarray, quality: int = 92) -> bytes:
    """JPEG bytes of an (H, W, 3) uint8 RGB image."""
    ok, buf = cv2.imencode(
        ".jpg", cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality]
    )
    if not ok:
        raise RuntimeError("OpenCV failed to encode a JPEG")
    return buf.tobytes()


def encode_label(label: np.ndarray) -> bytes:
    """8-bit grayscale PNG bytes of an (H, W) uint8 raw-id label image."""
    ok, buf = cv2.imencode(".png", np.ascontiguousarray(label, dtype=np.uint8))
    if not ok:
        raise RuntimeError("OpenCV failed to encode a PNG")
    return buf.tobytes()


def scan_bytes(xyz: np.ndarray, intensity: np.ndarray, label: np.ndarray) -> tuple[bytes, bytes]:
    """KITTI .bin bytes ((N, 4) float32) and .label bytes (N uint32, instance 0) of one scan."""
    cloud = np.empty((len(xyz), 4), dtype=np.float32)
    cloud[:, :3] = xyz
    cloud[:, 3] = intensity
    return cloud.tobytes(), np.asarray(label, dtype=np.uint32).astype("<u4").tobytes()


def write_frame(out: Path, index: int, stamp: float, rendering, os1_scan, vel_scan=None) -> None:
    """Write one frame's image, label image and scan(s)."""
    stem = frame_stem(index, stamp)
    atomic_write(out / CAMERA_DIR / f"{stem}.jpg", encode_image(rendering.rgb))
    atomic_write(out / LABEL_DIR / f"{stem}.png", encode_label(rendering.label))
    cloud, labels = scan_bytes(os1_scan.xyz, os1_scan.intensity, os1_scan.label)
    atomic_write(out / OS1_DIR / f"{index:06d}.bin", cloud)
    atomic_write(out / OS1_LABEL_DIR / f"{index:06d}.label", labels)
    if vel_scan is not None:
        v = vel_scan.valid
        cloud, labels = scan_bytes(vel_scan.xyz[v], vel_scan.intensity[v], vel_scan.label[v])
        atomic_write(out / VEL_DIR / f"{index:06d}.bin", cloud)
        atomic_write(out / VEL_LABEL_DIR / f"{index:06d}.label", labels)


def kitti_lines(poses: np.ndarray) -> bytes:
    """KITTI pose file text: each 4x4 pose as 12 row-major floats of its top 3x4 block."""
    return "".join(" ".join(f"{v:.9f}" for v in p[:3, :4].ravel()) + "\n" for p in poses).encode()


def transforms_yaml(t_lidar_camera: np.ndarray) -> bytes:
    """RELLIS-3D ``transforms.yaml``: the camera pose in the LIDAR frame (lidar->camera is its inverse)."""
    q = quaternion_from_rotation(t_lidar_camera[:3, :3])
    t = t_lidar_camera[:3, 3]
    doc = {
        "os1_cloud_node-pylon_camera_node": {
            "q": {"w": float(q[0]), "x": float(q[1]), "y": float(q[2]), "z": float(q[3])},
            "t": {"x": float(t[0]), "y": float(t[1]), "z": float(t[2])},
        }
    }
    return yaml.safe_dump(doc, sort_keys=False).encode()


def odometry_text(
    stamps: np.ndarray, poses: np.ndarray, covariances: np.ndarray, eulers: np.ndarray
) -> bytes:
    """``odometry.txt``: per line stamp, x y z roll pitch yaw (odometry T_world_body) and the 36
    row-major covariance entries in the same (x, y, z, roll, pitch, yaw) order."""
    lines = ["# stamp x y z roll pitch yaw cov[6x6 row-major, order x y z roll pitch yaw]\n"]
    for s, p, c, e in zip(stamps, poses, covariances, eulers):
        vals = [*p[:3, 3], *e, *c.ravel()]
        lines.append(f"{s:.6f} " + " ".join(f"{v:.9g}" for v in vals) + "\n")
    return "".join(lines).encode()


def npz_bytes(**arrays) -> bytes:
    """Bytes of an .npz archive (``np.load`` reads it): integer/bool members deflated, float ones
    stored (deflating float rasters costs seconds and saves little)."""
    buf = io.BytesIO()
    with zipfile.ZipFile(buf, "w") as archive:
        for name, value in arrays.items():
            value = np.asanyarray(value)
            member = io.BytesIO()
            np.lib.format.write_array(member, value, allow_pickle=False)
            method = zipfile.ZIP_STORED if value.dtype.kind == "f" else zipfile.ZIP_DEFLATED
            archive.writestr(
                zipfile.ZipInfo(f"{name}.npy", date_time=(2020, 1, 1, 0, 0, 0)),
                member.getvalue(),
                method,
            )
    return buf.getvalue()


def write_static(out: Path, meta: dict, **files: bytes) -> None:
    """Write the per-sequence files: ``sim_meta.yaml`` from ``meta`` and each name=bytes given."""
    for name, data in files.items():
        atomic_write(out / name, data)
    atomic_write(out / "sim_meta.yaml", yaml.safe_dump(meta, sort_keys=False).encode())

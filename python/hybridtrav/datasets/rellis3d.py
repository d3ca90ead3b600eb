"""RELLIS-3D readers: camera calibration, Ouster scans, point labels and label images.

Calibration (``load_calibration``): ``camera_info.txt`` holds one line "fx fy cx cy" (pixels, for the
1920x1200 images); ``transforms.yaml`` holds, under ``os1_cloud_node-pylon_camera_node``, a quaternion
``q: {w, x, y, z}`` and translation ``t: {x, y, z}`` that are the CAMERA POSE IN THE OUSTER FRAME
(T_lidar_camera), so the lidar -> camera transform is its inverse. The plumb-bob coefficients are not
in these files; the dataset's projection notebook uses ``RELLIS_PLUMB_BOB``.

Distortion default: the published images behave as already rectified. On the sample frame the
labelled Ouster points agree with the image labels 77.3 % of the time without distortion and 76.9 %
with it (67.8 % if points beyond the lens model's fold radius are not dropped), and points near class
boundaries lie closer to their class in the image without it; so ``load_calibration`` returns zero
distortion unless ``distortion="notebook"`` is asked for. See docs/projection.md for the figures.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
import yaml

__all__ = [
    "RellisCalibration",
    "RELLIS_PLUMB_BOB",
    "RELLIS_IMAGE_SIZE",
    "load_calibration",
    "read_ouster_bin",
    "read_point_labels",
    "read_label_image",
]

# (k1, k2, p1, p2, k3) from the dataset's lidar-to-image notebook.
RELLIS_PLUMB_BOB: tuple[float, ...] = (-0.134313, -0.025905, 0.002181, 0.00084, 0.0)
RELLIS_IMAGE_SIZE = (1920, 1200)  # width, height
_TRANSFORM_KEY = "os1_cloud_node-pylon_camera_node"


@dataclass(frozen=True)
class RellisCalibration:
    """Camera intrinsics and the Ouster -> camera extrinsic of a RELLIS-3D sequence.

    ``K`` (3, 3) and ``distortion`` (5,) (k1, k2, p1, p2, k3) are for ``width`` x ``height`` images;
    ``T_camera_lidar`` (4, 4) maps Ouster-frame points into the camera optical frame. All float64.
    """

    K: np.ndarray
    distortion: np.ndarray
    T_camera_lidar: np.ndarray
    width: int = RELLIS_IMAGE_SIZE[0]
    height: int = RELLIS_IMAGE_SIZE[1]

    def camera(self, width: int | None = None, height: int | None = None):
        """A ``hybridtrav.PinholeCamera`` for the full images, or scaled to ``width`` x ``height``."""
        from hybridtrav._core import PinholeCamera

        camera = PinholeCamera(self.K, self.width, self.height, self.distortion)
        if width is None and height is None:
            return camera
        if width is None or height is None:
            raise ValueError("give both width and height to scale the camera, or neither")
        return camera.scaled(width, height)


def _read_intrinsics(path: Path) -> np.ndarray:
    if not path.is_file():
        raise FileNotFoundError(f"RELLIS-3D intrinsics file not found: {path}")
    fields = path.read_text().split()
    try:
        values = [float(f) for f in fields]
    except ValueError:
        raise ValueError(f"{path}: expected four numbers 'fx fy cx cy', got {' '.join(fields)!r}") from None
    if len(values) != 4:
        raise ValueError(f"{path}: expected four numbers 'fx fy cx cy', got {len(values)}")
    fx, fy, cx, cy = values
    if not all(np.isfinite(values)) or fx <= 0 or fy <= 0:
        raise ValueError(f"{path}: focal lengths must be positive and all values finite, got {values}")
    return np.array([[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]])


def _quaternion_matrix(w: float, x: float, y: float, z: float, path: Path) -> np.ndarray:
    q = np.array([w, x, y, z], dtype=np.float64)
    norm = np.linalg.norm(q)
    if not np.isfinite(norm) or abs(norm - 1.0) > 1e-3:
        raise ValueError(f"{path}: quaternion q must have unit norm, got |q| = {norm:.6g}")
    w, x, y, z = q / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _read_extrinsic(path: Path) -> np.ndarray:
    """T_lidar_camera (the camera pose in the Ouster frame) from transforms.yaml."""
    if not path.is_file():
        raise FileNotFoundError(f"RELLIS-3D extrinsics file not found: {path}")
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as error:
        raise ValueError(f"{path}: not valid YAML ({error})") from None
    if not isinstance(data, dict) or _TRANSFORM_KEY not in data:
        keys = sorted(data) if isinstance(data, dict) else type(data).__name__
        raise ValueError(f"{path}: expected the key {_TRANSFORM_KEY!r}, found {keys}")
    entry = data[_TRANSFORM_KEY]
    try:
        q = [float(entry["q"][k]) for k in ("w", "x", "y", "z")]
        t = [float(entry["t"][k]) for k in ("x", "y", "z")]
    except (KeyError, TypeError, ValueError) as error:
        raise ValueError(
            f"{path}: {_TRANSFORM_KEY} needs numbers q: {{w, x, y, z}} and t: {{x, y, z}} ({error!r})"
        ) from None
    if not np.all(np.isfinite(t)):
        raise ValueError(f"{path}: translation t must be finite, got {t}")
    T = np.eye(4)
    T[:3, :3] = _quaternion_matrix(*q, path=path)
    T[:3, 3] = t
    return T


def load_calibration(
    folder: str | Path, distortion: Literal["rectified", "notebook"] | tuple[float, ...] = "rectified"
) -> RellisCalibration:
    """Read ``camera_info.txt`` and ``transforms.yaml`` from ``folder`` into a ``RellisCalibration``.

    ``distortion``: ``"rectified"`` (default, zero coefficients: what the published images support),
    ``"notebook"`` (the dataset notebook's plumb-bob coefficients) or explicit (k1, k2, p1, p2, k3).
    Missing files raise FileNotFoundError; malformed ones ValueError naming the file and the problem.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise FileNotFoundError(f"RELLIS-3D calibration folder not found: {folder}")
    K = _read_intrinsics(folder / "camera_info.txt")
    T_lidar_camera = _read_extrinsic(folder / "transforms.yaml")
    R, t = T_lidar_camera[:3, :3], T_lidar_camera[:3, 3]
    T_camera_lidar = np.eye(4)
    T_camera_lidar[:3, :3] = R.T
    T_camera_lidar[:3, 3] = -R.T @ t
    if isinstance(distortion, str):
        if distortion == "rectified":
            coefficients = np.zeros(5)
        elif distortion == "notebook":
            coefficients = np.array(RELLIS_PLUMB_BOB)
        else:
            raise ValueError(f"distortion must be 'rectified', 'notebook' or 5 coefficients, got {distortion!r}")
    else:
        coefficients = np.asarray(distortion, dtype=np.float64)
        if coefficients.shape != (5,) or not np.all(np.isfinite(coefficients)):
            raise ValueError(f"distortion must be 5 finite numbers (k1, k2, p1, p2, k3), got {distortion!r}")
    return RellisCalibration(K=K, distortion=coefficients, T_camera_lidar=T_camera_lidar)


def read_ouster_bin(path: str | Path) -> np.ndarray:
    """(N, 4) float32 (x, y, z, intensity) from a KITTI-style .bin; no-return points are all zeros."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"scan file not found: {path}")
    size = path.stat().st_size
    if size % 16:  # checked on bytes: numpy would silently drop a truncated trailing float
        raise ValueError(f"{path}: size {size} bytes is not a multiple of 16 (float32 x, y, z, intensity)")
    return np.fromfile(path, dtype=np.float32).reshape(-1, 4)


def read_point_labels(path: str | Path) -> np.ndarray:
    """(N,) uint16 raw class ids from a SemanticKITTI-style .label (low 16 bits of each uint32)."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"label file not found: {path}")
    if path.stat().st_size % 4:
        raise ValueError(f"{path}: size {path.stat().st_size} bytes is not a multiple of 4 (uint32 per point)")
    return (np.fromfile(path, dtype=np.uint32) & 0xFFFF).astype(np.uint16)


def read_label_image(path: str | Path) -> np.ndarray:
    """(H, W) uint8 raw class ids from an id label PNG (pylon_camera_node_label_id)."""
    import cv2

    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"label image not found: {path}")
    image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
    if image is None:
        raise ValueError(f"{path}: not a readable image")
    if image.ndim != 2 or image.dtype != np.uint8:
        raise ValueError(f"{path}: expected an 8-bit single-channel id image, got shape {image.shape} {image.dtype}")
    return image

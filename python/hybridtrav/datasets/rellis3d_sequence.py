"""A RELLIS-3D sequence folder (or a simulated one in the same layout) as a sequence of Frames.

Layout (RELLIS-3D's own, which ``hybridtrav sim`` writes too)::

    pylon_camera_node/frameNNNNNN-<sec>_<msec>.jpg       camera images
    pylon_camera_node_label_id/<same stem>.png           label images (optional: oracle segmenter)
    os1_cloud_node_kitti_bin/NNNNNN.bin                  Ouster scans, float32 x y z intensity
    poses.txt                                            KITTI 3x4 rows: T_map_lidar per scan
    camera_info.txt, transforms.yaml                     calibration (see rellis3d.load_calibration)
    times.txt, odometry.txt                              simulator extras: stamps, pose covariance

A flat folder holding the same files side by side (as the shipped sample frame does) is read too.
Scan ``NNNNNN`` is paired with the image whose stem starts with ``frameNNNNNN``; a missing
``poses.txt`` means the identity pose (a single frame). Stamps come from ``times.txt`` when present,
else from the image name (``<sec>_<msec>``), else 0.1 s per frame. The pose covariance comes from
``odometry.txt`` (the simulator's odometry uncertainty, moved from the body to the LIDAR) when
present. No-return points (all zeros) are dropped.
"""

from __future__ import annotations

import logging
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Optional

import numpy as np
import yaml

from hybridtrav.datasets.rellis3d import load_calibration, read_label_image, read_ouster_bin
from hybridtrav.datasets.sources import warn_missing_parts
from hybridtrav.pipeline.frame import CameraCalibration, Frame

_IMAGE_DIR, _LABEL_DIR, _SCAN_DIR = "pylon_camera_node", "pylon_camera_node_label_id", "os1_cloud_node_kitti_bin"
_IMAGE_STEM = re.compile(r"^frame(\d+)-(\d+)_(\d+)$")
_POINT_BYTES = 16  # float32 x, y, z, intensity
log = logging.getLogger(__name__)


@dataclass
class _Entry:
    index: int
    scan: Optional[Path]
    image: Optional[Path]
    label: Optional[Path]


def _read_image(path: Path) -> np.ndarray:
    import cv2

    data = cv2.imread(str(path), cv2.IMREAD_COLOR)
    if data is None:
        raise ValueError(f"{path}: not a readable image (corrupt or not an image file)")
    return np.ascontiguousarray(cv2.cvtColor(data, cv2.COLOR_BGR2RGB))


def _read_matrix_rows(path: Path, columns: int, what: str) -> np.ndarray:
    """The rows of a text file of ``columns`` numbers per line (blank lines and ``#`` comments skipped);
    ValueError naming the file, the line and what the line should hold (``what``)."""
    rows = []
    for number, line in enumerate(path.read_text(errors="replace").splitlines(), start=1):
        fields = line.split("#", 1)[0].split()
        if not fields:
            continue
        if len(fields) != columns:
            raise ValueError(f"{path} line {number}: expected {columns} numbers ({what}), got {len(fields)}")
        try:
            values = [float(f) for f in fields]
        except ValueError:
            bad = next(f for f in fields if not _is_number(f))
            raise ValueError(f"{path} line {number}: {bad!r} is not a number (expected {what})") from None
        if not np.all(np.isfinite(values)):
            raise ValueError(f"{path} line {number}: numbers must be finite (expected {what})")
        rows.append(values)
    if not rows:
        raise ValueError(f"{path} is empty: expected one line of {columns} numbers ({what}) per frame")
    return np.array(rows, dtype=np.float64)


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _checked_scans(scans: dict[int, Path]) -> dict[int, Path]:
    """Refuse truncated scans up front (not after an hour of processing); warn about empty ones and
    leave them out (their frames have no cloud)."""
    sizes = {index: path.stat().st_size for index, path in scans.items()}
    truncated = sorted(scans[i] for i, size in sizes.items() if size % _POINT_BYTES)
    if truncated:
        more = f" (and {len(truncated) - 1} more)" if len(truncated) > 1 else ""
        raise ValueError(f"{truncated[0]}: size {truncated[0].stat().st_size} bytes is not a multiple of "
                         f"{_POINT_BYTES} (float32 x, y, z, intensity per point): a truncated scan{more}; "
                         "copy it again or delete it")
    empty = sorted(scans[i] for i, size in sizes.items() if size == 0)
    if empty:
        more = f" and {len(empty) - 1} more" if len(empty) > 1 else ""
        log.warning("%s%s: empty scan file (0 bytes), read as a frame without a cloud", empty[0], more)
    return {i: path for i, path in scans.items() if sizes[i] > 0}


def _euler_zyx(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class Rellis3DSequence:
    """Frames of a RELLIS-3D (or simulated) sequence folder; ``len()``, indexing and iteration.

    ``distortion`` is passed to ``load_calibration`` (default: the images are treated as rectified).
    """

    def __init__(self, folder: str | Path, distortion: str = "rectified"):
        self.folder = Path(folder)
        if not self.folder.is_dir():
            raise FileNotFoundError(f"sequence folder not found: {self.folder}")
        self._entries = self._index()
        if not self._entries:
            raise FileNotFoundError(
                f"{self.folder}: no scans ({_SCAN_DIR}/*.bin) or images ({_IMAGE_DIR}/*.jpg) found"
            )
        warn_missing_parts(self.folder, len(self._entries), sum(e.scan is None for e in self._entries),
                           sum(e.image is None for e in self._entries), f"{_SCAN_DIR}/NNNNNN.bin",
                           f"{_IMAGE_DIR}/frameNNNNNN-*.jpg")
        self.calibration = load_calibration(self.folder, distortion=distortion)
        self._poses = self._read_poses()
        self._stamps = self._read_stamps()
        self._covariances = self._read_covariances()
        self.T_body_lidar = self._read_body_lidar()

    # --- the index ---------------------------------------------------------------------------
    def _sub(self, name: str) -> Path:
        sub = self.folder / name
        return sub if sub.is_dir() else self.folder

    def _index(self) -> list[_Entry]:
        scans = _checked_scans({int(p.stem): p for p in self._sub(_SCAN_DIR).glob("*.bin") if p.stem.isdigit()})
        images: dict[int, Path] = {}
        for p in self._sub(_IMAGE_DIR).glob("frame*.jpg"):
            match = _IMAGE_STEM.match(p.stem)
            if match:
                images[int(match.group(1))] = p
        label_dir = self._sub(_LABEL_DIR)
        entries = []
        for index in sorted(set(scans) | set(images)):
            image = images.get(index)
            label = None
            if image is not None:
                candidate = label_dir / f"{image.stem}.png"
                label = candidate if candidate.is_file() else None
            entries.append(_Entry(index, scans.get(index), image, label))
        return entries

    def _read_poses(self) -> Optional[np.ndarray]:
        path = self.folder / "poses.txt"
        if not path.is_file():
            if len(self._entries) > 1:
                raise FileNotFoundError(f"{path} is missing: a sequence of several frames needs its poses")
            return None
        rows = _read_matrix_rows(path, 12, "a KITTI pose: the 3x4 matrix T_map_lidar row by row")
        if len(rows) <= self._entries[-1].index:
            raise ValueError(f"{path}: {len(rows)} poses, but frame {self._entries[-1].index} exists")
        poses = np.tile(np.eye(4), (len(rows), 1, 1))
        poses[:, :3, :4] = rows.reshape(-1, 3, 4)
        return poses

    def _read_stamps(self) -> np.ndarray:
        path = self.folder / "times.txt"
        last = self._entries[-1].index
        if path.is_file():
            stamps = _read_matrix_rows(path, 1, "the frame's stamp in seconds")[:, 0]
            if len(stamps) <= last:
                raise ValueError(f"{path}: {len(stamps)} stamps, but frame {last} exists")
            return stamps
        stamps = np.arange(last + 1) * 0.1
        for entry in self._entries:
            match = _IMAGE_STEM.match(entry.image.stem) if entry.image else None
            if match:
                stamps[entry.index] = int(match.group(2)) + int(match.group(3)) / 1000.0
        return stamps

    def _read_covariances(self) -> Optional[np.ndarray]:
        path = self.folder / "odometry.txt"
        if not path.is_file():
            return None
        rows = _read_matrix_rows(path, 1 + 6 + 36, "stamp, x y z roll pitch yaw, 36 covariance values")
        T_body_lidar = self._read_body_lidar()
        T_body_lidar = np.eye(4) if T_body_lidar is None else T_body_lidar
        from hybridtrav.io.ros_geometry import propagate_pose_covariance

        covariances = []
        for row in rows:
            T_map_body = np.eye(4)
            T_map_body[:3, :3] = _euler_zyx(*row[4:7])
            T_map_body[:3, 3] = row[1:4]
            covariances.append(propagate_pose_covariance(row[7:].reshape(6, 6), T_map_body, T_body_lidar))
        return np.array(covariances)

    def _read_body_lidar(self) -> Optional[np.ndarray]:
        """The simulator's ``T_body_lidar`` (sim_meta.yaml); None for RELLIS-3D itself, which has no body
        frame (the robot's heading then comes from the camera, planning/heading.py)."""
        meta = self.folder / "sim_meta.yaml"
        if not meta.is_file():
            return None
        value = (yaml.safe_load(meta.read_text()) or {}).get("T_body_lidar")
        return None if value is None else np.asarray(value, dtype=float)

    # --- access ------------------------------------------------------------------------------
    def __len__(self) -> int:
        return len(self._entries)

    def __iter__(self) -> Iterator[Frame]:
        for i in range(len(self)):
            yield self[i]

    def __getitem__(self, i: int) -> Frame:
        entry = self._entries[i]
        points = None
        if entry.scan is not None:
            scan = read_ouster_bin(entry.scan)
            keep = np.any(scan[:, :3] != 0.0, axis=1)
            points = np.ascontiguousarray(scan[keep, :3])
        image = labels = camera = None
        if entry.image is not None:
            image = _read_image(entry.image)
            height, width = image.shape[:2]
            calibration = self.calibration
            camera = CameraCalibration(K=calibration.K, distortion=calibration.distortion, width=width,
                                       height=height, T_camera_lidar=calibration.T_camera_lidar)
            if entry.label is not None:
                labels = read_label_image(entry.label)
        pose = self._poses[entry.index] if self._poses is not None else np.eye(4)
        covariance = self._covariances[entry.index] if self._covariances is not None else None
        return Frame(T_map_lidar=pose, stamp=float(self._stamps[entry.index]), points=points, image=image,
                     pose_covariance=covariance, camera=camera, labels=labels, index=entry.index,
                     T_body_lidar=self.T_body_lidar)

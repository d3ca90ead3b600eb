"""Pick the right reader for a path: a RELLIS-3D or simulated sequence folder, or a ROS bag.

- a folder with ``os1_cloud_node_kitti_bin/``, ``pylon_camera_node/``, ``poses.txt`` or a flat set of
  scans/images with ``camera_info.txt`` -> ``Rellis3DSequence`` (simulated sequences included);
- a ``.bag`` file, an ``.mcap`` or ``.db3`` file, or a ROS 2 bag folder (``metadata.yaml``) ->
  ``RosbagSequence`` (needs the ``bags`` extra), with the topics given or picked when unambiguous.
"""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Iterable, Optional

from hybridtrav.pipeline.frame import Frame

log = logging.getLogger(__name__)


def warn_missing_parts(source: str | Path, total: int, without_cloud: int, without_image: int,
                       cloud_name: str, image_name: str) -> None:
    """Warn (one line each) when frames of ``source`` lack a LIDAR cloud or a camera image: without
    clouds the map stays unknown, without images there is no semantic cost."""
    if total == 0:
        return
    if without_cloud == total:
        log.warning("%s: none of its %d frames has a LIDAR cloud (%s): the elevation map and every cost "
                    "will stay unknown", source, total, cloud_name)
    elif without_cloud:
        log.warning("%s: %d of %d frames have no LIDAR cloud (%s): the map is not updated at those frames",
                    source, without_cloud, total, cloud_name)
    if without_image == total:
        log.warning("%s: none of its %d frames has a camera image (%s): no semantic cost, geometry only",
                    source, total, image_name)
    elif without_image:
        log.warning("%s: %d of %d frames have no camera image (%s): no new semantic evidence at those frames",
                    source, without_image, total, image_name)


def is_bag(path: Path) -> bool:
    """True for ROS 1 .bag files, ROS 2 .mcap/.db3 files and ROS 2 bag folders."""
    return path.suffix in (".bag", ".mcap", ".db3") or (path.is_dir() and (path / "metadata.yaml").is_file())


def open_source(path: str | Path, topics: Optional[dict[str, str]] = None) -> Iterable[Frame]:
    """The frames at ``path`` (see the module docstring); FileNotFoundError/ValueError explain why not."""
    path = Path(path)
    if not path.exists():
        raise FileNotFoundError(f"input not found: {path}")
    if is_bag(path):
        from hybridtrav.datasets.rosbag import RosbagSequence

        return RosbagSequence(path if path.suffix != ".db3" and path.suffix != ".mcap" else path.parent
                              if (path.parent / "metadata.yaml").is_file() else path, **(topics or {}))
    if path.is_dir():
        from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence

        return Rellis3DSequence(path)
    raise ValueError(f"{path}: not a sequence folder (RELLIS-3D layout) nor a ROS bag (.bag, .mcap, .db3)")

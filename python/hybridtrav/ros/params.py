"""The node's ROS parameters (`~name` private parameters), checked by one pydantic model.

Topic names, frames, the pose source, waits and the mode come from here; everything about the
pipeline itself (mapper, geometry, segmentation, fusion, the generation period) comes from the
project's YAML configuration, named by `~config` and patched by `~config_overrides` (a nested
dict, as `rosparam` loads it). `~generation_period`, when set, overrides `live.generation_period`.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from hybridtrav.layers import FUSED_COST
from hybridtrav.pipeline.frame import check_rigid_transform


class NodeParams(BaseModel):
    """Every `~parameter` of the node, with its default (see docs/ros.md for the table)."""

    model_config = ConfigDict(extra="forbid")

    # inputs
    cloud_topic: str = "points"
    image_topic: str = "camera/image_raw"
    image_compressed: bool = Field(
        False, description="image_topic carries sensor_msgs/CompressedImage"
    )
    camera_info_topic: str = "camera/camera_info"
    labels_topic: str = Field("camera/labels", description="raw class-id images (oracle segmenter)")
    pose_source: Literal["tf", "odometry", "pose"] = "tf"
    pose_topic: str = Field("odom", description="nav_msgs/Odometry or PoseWithCovarianceStamped")
    # frames: empty = take the frame from the message header
    map_frame: str = "map"
    body_frame: str = Field("base_link", description="child frame of a PoseWithCovarianceStamped")
    lidar_frame: str = ""
    camera_frame: str = ""
    T_camera_lidar: list[float] | None = Field(None, description="16 numbers, row-major; None = TF")
    T_body_lidar: list[float] | None = Field(None, description="16 numbers, row-major; None = TF")
    # robustness
    transform_timeout: float = Field(0.2, ge=0.0, description="s to wait for a pose or transform")
    max_lag: float = Field(
        1.0, gt=0.0, description="inputs older than the newest cloud by more are stale"
    )
    sync_tolerance: float = Field(
        0.01, ge=0.0, description="s between an image and its label image"
    )
    pose_history: float = Field(10.0, gt=0.0, description="s of Odometry/pose samples kept")
    # processing and outputs
    mode: Literal["live", "replay"] = "live"
    generation_period: float | None = Field(None, gt=0.0)
    config: str | None = None
    config_overrides: dict[str, Any] = Field(default_factory=dict)
    cost_layer: str = FUSED_COST
    stats_period: float = Field(1.0, gt=0.0, description="s between ~stats messages (live mode)")
    whole_drive_dir: str = Field("", description="folder for the whole drive's map files, written at "
                                 "shutdown (pipeline/whole_drive_files.py); empty: not written")
    queue_size: int = Field(10, ge=1, description="rospy subscriber queue length")

    @field_validator("T_camera_lidar", "T_body_lidar")
    @classmethod
    def _rigid(cls, value: list[float] | None, info) -> list[float] | None:
        if value is not None:
            if len(value) != 16:
                raise ValueError(
                    f"{info.field_name} needs 16 numbers (row-major 4x4), got {len(value)}"
                )
            check_rigid_transform(
                np.asarray(value, dtype=np.float64).reshape(4, 4), info.field_name
            )
        return value

    @staticmethod
    def matrix(value: list[float] | None) -> np.ndarray | None:
        """A 16-number parameter as a 4x4 float64 matrix (None stays None)."""
        return None if value is None else np.asarray(value, dtype=np.float64).reshape(4, 4)


def read_node_params(private: dict[str, Any]) -> NodeParams:
    """NodeParams from the node's private parameters (rospy.get_param('~')); ValueError naming
    the parameter on a bad or unknown one."""
    try:
        return NodeParams.model_validate(dict(private))
    except ValidationError as error:
        raise ValueError(f"invalid ROS parameters of the hybridtrav node: {error}") from None

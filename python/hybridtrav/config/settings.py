"""The pipeline's configuration: one typed model, validated once when it is loaded.

Every section is the configured module's own model: ``mapper`` an ElevationMapperConfig (on top of
``config/mapper.yaml``), ``geometry`` a GeometricTraversabilityConfig (on top of the robot preset
named by ``robot``), ``projection`` a SemanticProjectorConfig (on top of
``config/projection/default.yaml``), ``planner`` the PlannerConfig (its footprint, turning radius and
in-place turning from the robot preset unless set). Unknown keys are refused everywhere, so ``dump-config`` prints every
setting and loading that dump back gives the same configuration. Load order: the shipped
``config/pipeline/default.yaml``, the user's file, explicit overrides, then
``HYBRIDTRAV_<SECTION>__<FIELD>`` environment variables (``HYBRIDTRAV_FUSION__ALPHA=0.7``).
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any, Literal, Optional

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from hybridtrav.config.environment import ENV_PREFIX, check_variables, environment_overrides
from hybridtrav.config.loading import (SettingsError, describe_validation_error, load_yaml, merge, preset_path,
                                      shipped_config)
from hybridtrav.geometry.robots import RobotPreset, load_robot_preset
from hybridtrav.geometry.traversability import GeometricTraversabilityConfig
from hybridtrav.layers import ELEVATION, FUSED_COST, GEOMETRIC_COST, SEMANTIC_COST
from hybridtrav.mapping.elevation_mapper import ElevationMapperConfig
from hybridtrav.mapping.global_map import GlobalMapSettings
from hybridtrav.planning.planner import PlannerConfig, robot_planner_fields
from hybridtrav.semantics.projector import SemanticProjectorConfig


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SegmentationSettings(_Section):
    """Which segmenter turns images into class masks, and the mask size the projector reads."""

    kind: Literal["oracle", "torchscript", "none"] = "torchscript"
    model: Optional[str] = Field(None, description="TorchScript file; None = the shipped demo model")
    mask_size: tuple[int, int] = Field((640, 400), description="(width, height) of the class mask")
    device: str = "cpu"
    ahead: bool = Field(True, description="replay: segment the next frame's image in a thread while this "
                        "frame is mapped (same maps, the cores shared; pipeline/segment_ahead.py)")

    @model_validator(mode="after")
    def _positive_mask(self) -> "SegmentationSettings":
        if min(self.mask_size) < 8:
            raise ValueError(f"mask_size must be at least 8x8 pixels, got {self.mask_size}")
        return self


class FusionSettings(_Section):
    """Eq. 5 weights and the policy where only one of the two costs is known (see fusion.py); with
    ``mode: risk`` also the risk layers (semantics/risk.py, docs/risk.md): CVaR level, class prior."""

    alpha: float = Field(0.5, ge=0.0)
    beta: float = Field(0.5, ge=0.0)
    one_known: Literal["use_known", "unknown"] = "use_known"
    mode: Literal["eq5", "risk"] = Field("eq5", description="eq5: fused_cost only; risk: also the risk layers")
    cvar_alpha: float = Field(0.9, gt=0.0, lt=1.0, description="risk_cost = CVaR at this level, in (0, 1)")
    prior: Optional[str] = Field(None, description="class prior YAML; None = the training worlds' frequencies")
    prior_strength: float = Field(1.0, gt=0.0, description="pseudo-observations the prior is worth")

    @model_validator(mode="after")
    def _some_weight(self) -> "FusionSettings":
        if self.alpha + self.beta <= 0.0:
            raise ValueError("fusion weights alpha and beta must not both be 0")
        return self


class OutputSettings(_Section):
    """What `run`/`demo` write: nav2 map files, the layer archive, bags, pictures, the video, rerun.

    Sized for long recordings: per-frame pictures are off unless asked for (``pictures``, every
    ``pictures_every``-th frame), the drive video is encoded as it goes by a background render worker
    (pipeline/render_worker.py, policy ``render_when_busy``), bags are streamed to disk."""

    nav2_mode: Literal["trinary", "scale"] = "trinary"
    occupied_thresh: float = Field(0.65, gt=0.0, lt=1.0)
    free_thresh: float = Field(0.196, gt=0.0, lt=1.0)
    bags: list[Literal["ros1", "ros2"]] = ["ros1", "ros2"]
    bag_every: int = Field(100, ge=1, description="write every n-th frame's map into the bags (and the last)")
    bag_compression: bool = Field(True, description="LZ4 chunks (ROS 1), zstd messages (ROS 2)")
    bag_layers: list[str] = [ELEVATION, GEOMETRIC_COST, SEMANTIC_COST, FUSED_COST]
    pictures: bool = Field(False, description="write frames/NNNNNN.png (every pictures_every-th frame)")
    pictures_every: int = Field(1, ge=1, description="with pictures: every n-th frame gets a picture")
    animation: bool = Field(True, description="drive.mp4, the drive at the data's real rate (imageio-ffmpeg)")
    animation_every: int = Field(5, ge=1, description="draw every n-th frame for the video (held until the next)")
    video_fps: float = Field(2.0, gt=0.0, description="frame rate of drive.mp4 (pictures keep their stamps): "
                             "10 Hz data / animation_every 5 = 2, each picture encoded once")
    video_style: Literal["fast", "figure"] = Field(
        "fast", description="video pictures drawn with arrays (fast, ~10 ms) or as the matplotlib frame pictures")
    render_when_busy: Literal["drop", "wait"] = Field(
        "drop", description="render queue full: drop the frame's picture (run never waits) or wait")
    render_queue: int = Field(4, ge=1, description="frames waiting for the render worker at most")
    render_worker: Literal["process", "thread"] = "process"
    rerun: bool = False


class LiveSettings(_Section):
    """Live (asynchronous) mode: the map-generation timer and the input queue depths."""

    generation_period: float = Field(0.2, gt=0.0, description="s between traversability-map generations")
    cloud_queue: int = Field(2, ge=1)
    image_queue: int = Field(2, ge=1)


class PipelineConfig(_Section):
    """Everything the pipeline needs; see config/pipeline/default.yaml for the documented defaults."""

    robot: str = "warthog"
    mapper: ElevationMapperConfig
    geometry: GeometricTraversabilityConfig
    projection: SemanticProjectorConfig
    semantic_costs: Optional[str] = Field(None, description="cost table YAML; None = the shipped table")
    segmentation: SegmentationSettings = SegmentationSettings()
    fusion: FusionSettings = FusionSettings()
    planner: PlannerConfig = PlannerConfig()
    outputs: OutputSettings = OutputSettings()
    live: LiveSettings = LiveSettings()
    global_map: GlobalMapSettings = GlobalMapSettings()

    @model_validator(mode="before")
    @classmethod
    def _module_defaults(cls, data: Any) -> Any:
        """Sections given as mappings override their module's shipped defaults (missing ones take them)."""
        if not isinstance(data, dict):
            return data
        data = dict(data)
        sections = {
            "mapper": ElevationMapperConfig.defaults,
            "geometry": lambda: _robot(data.get("robot", "warthog")).geometric,
            "projection": lambda: SemanticProjectorConfig.from_yaml(shipped_config("projection", "default.yaml")),
        }
        for name, defaults in sections.items():
            value = data.get(name)
            if value is None or isinstance(value, dict):
                data[name] = merge(defaults().model_dump(), value or {})
        return data

    @model_validator(mode="after")
    def _planner_footprint(self) -> "PipelineConfig":
        missing = self.planner.missing_robot_fields()
        if missing:
            from_robot = robot_planner_fields(self.robot_preset())
            self.planner = self.planner.model_copy(update={name: from_robot[name] for name in missing})
        return self

    def robot_preset(self) -> RobotPreset:
        """The robot preset named by ``robot``, its geometric values replaced by the ``geometry`` section."""
        return _robot(self.robot).model_copy(update={"geometric": self.geometry})


def _robot(name: Any) -> RobotPreset:
    if not isinstance(name, str):
        raise ValueError(f"robot must be the name or path of a robot preset, got {name!r}")
    try:
        return load_robot_preset(name)
    except (OSError, yaml.YAMLError) as error:
        raise ValueError(f"robot: {error}") from None


def load_pipeline_config(
    path: Optional[str | Path] = None,
    overrides: Optional[dict[str, Any]] = None,
    use_environment: bool = True,
) -> PipelineConfig:
    """Build the configuration from the shipped defaults, ``path``, ``overrides`` and the
    environment, in that order. Errors name the source and the field (or the variable)."""

    data = load_yaml(preset_path("pipeline", "default"))
    user = load_yaml(path) if path is not None else {}
    env = {}
    if use_environment and any(name.upper().startswith(ENV_PREFIX) for name in os.environ):
        check_variables(os.environ, PipelineConfig().model_dump())
        env = environment_overrides()
    for layer in (user, overrides or {}, env):
        data = merge(data, layer)
    try:
        return PipelineConfig.model_validate(data)
    except ValidationError as error:
        source = f" (from {path})" if path is not None else ""
        raise SettingsError(f"invalid pipeline configuration{source}: {describe_validation_error(error)}") from None

"""The pipeline's configuration: one YAML file (shipped default plus robot presets), validated here.

Sections map to the modules they configure. The module sections (``mapper``, ``geometry``,
``projection``) are passed on to those modules' own models, which check them (``geometry`` holds
overrides of the robot preset named by ``robot``); the rest is checked here. Load order: the
shipped ``config/pipeline/default.yaml``, then the user's file, then explicit overrides, then
``HYBRIDTRAV_<SECTION>__<FIELD>`` environment variables (``HYBRIDTRAV_FUSION__ALPHA=0.7``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal, Optional

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from hybridtrav.settings import SettingsError, environment_overrides, load_yaml, merge, preset_path


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid")


class SegmentationSettings(_Section):
    """Which segmenter turns images into class masks, and the mask size the projector reads."""

    kind: Literal["oracle", "torchscript", "none"] = "torchscript"
    model: Optional[str] = Field(None, description="TorchScript file; None = the shipped demo model")
    mask_size: tuple[int, int] = Field((640, 400), description="(width, height) of the class mask")
    device: str = "cpu"

    @model_validator(mode="after")
    def _positive_mask(self) -> "SegmentationSettings":
        if min(self.mask_size) < 8:
            raise ValueError(f"mask_size must be at least 8x8 pixels, got {self.mask_size}")
        return self


class FusionSettings(_Section):
    """Eq. 5 weights and the policy where only one of the two costs is known (see fusion.py)."""

    alpha: float = Field(0.5, ge=0.0)
    beta: float = Field(0.5, ge=0.0)
    one_known: Literal["use_known", "unknown"] = "use_known"

    @model_validator(mode="after")
    def _some_weight(self) -> "FusionSettings":
        if self.alpha + self.beta <= 0.0:
            raise ValueError("fusion weights alpha and beta must not both be 0")
        return self


class PlannerSettings(_Section):
    """A* settings (see planning.PlannerConfig)."""

    footprint_radius: float = Field(1.05, ge=0.0)
    cost_weight: float = Field(10.0, ge=0.0)
    unknown: Literal["lethal", "cost"] = "cost"
    unknown_cost: float = Field(0.5, ge=0.0, lt=1.0)
    max_unknown_fraction: float = Field(0.3, ge=0.0, le=1.0)


class OutputSettings(_Section):
    """What `run`/`demo` write: nav2 map files, the layer archive, bags, pictures, rerun."""

    nav2_mode: Literal["trinary", "scale"] = "trinary"
    occupied_thresh: float = Field(0.65, gt=0.0, lt=1.0)
    free_thresh: float = Field(0.196, gt=0.0, lt=1.0)
    bags: list[Literal["ros1", "ros2"]] = ["ros1", "ros2"]
    bag_every: int = Field(5, ge=1, description="write every n-th frame's map into the bags (and the last)")
    bag_layers: list[str] = ["elevation", "geometric_cost", "semantic_cost", "fused_cost"]
    pictures: bool = True
    animation: bool = True
    rerun: bool = False


class LiveSettings(_Section):
    """Live (asynchronous) mode: the map-generation timer and the input queue depths."""

    generation_period: float = Field(0.2, gt=0.0, description="s between traversability-map generations")
    cloud_queue: int = Field(2, ge=1)
    image_queue: int = Field(2, ge=1)


class PipelineConfig(_Section):
    """Everything the pipeline needs; see config/pipeline/default.yaml for the documented defaults."""

    robot: str = "warthog"
    mapper: dict[str, Any] = Field(default_factory=dict)
    geometry: dict[str, Any] = Field(default_factory=dict)
    projection: dict[str, Any] = Field(default_factory=dict)
    semantic_costs: Optional[str] = Field(None, description="cost table YAML; None = the shipped table")
    segmentation: SegmentationSettings = SegmentationSettings()
    fusion: FusionSettings = FusionSettings()
    planner: PlannerSettings = PlannerSettings()
    outputs: OutputSettings = OutputSettings()
    live: LiveSettings = LiveSettings()


def load_pipeline_config(
    path: Optional[str | Path] = None,
    overrides: Optional[dict[str, Any]] = None,
    use_environment: bool = True,
) -> PipelineConfig:
    """Build the configuration from the shipped defaults, ``path``, ``overrides`` and the
    environment, in that order. Errors name the source and the field."""
    data = load_yaml(preset_path("pipeline", "default"))
    user = load_yaml(path) if path is not None else {}
    env = environment_overrides() if use_environment else {}
    for layer in (user, overrides or {}, env):
        data = merge(data, layer)
    try:
        return PipelineConfig.model_validate(data)
    except ValidationError as error:
        source = f" (from {path})" if path is not None else ""
        raise SettingsError(f"invalid pipeline configuration{source}: {error}") from None

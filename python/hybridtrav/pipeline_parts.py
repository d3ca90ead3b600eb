"""Builds the pipeline's modules from its configuration (one place that knows every module's config).

Each module keeps its own validated config model; the pipeline's YAML sections are overrides merged
onto that module's shipped defaults (``config/mapper.yaml``, the robot preset, the projector's
``config/projection/default.yaml``).
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

from hybridtrav.frame import CameraCalibration
from hybridtrav.pipeline_config import PipelineConfig
from hybridtrav.settings import SettingsError, merge

DEMO_MODEL = "erfnet_demo.pt"


def make_mapper(config: PipelineConfig):
    """The ElevationMapper: ``config/mapper.yaml`` with the ``mapper`` section on top."""
    from hybridtrav.elevation_mapper import ElevationMapper, ElevationMapperConfig

    defaults = ElevationMapperConfig.defaults().model_dump()
    return ElevationMapper(ElevationMapperConfig.model_validate(merge(defaults, config.mapper)))


def robot_preset(config: PipelineConfig):
    """The robot preset named by ``robot`` with the ``geometry`` overrides of its geometric values."""
    from hybridtrav.geometric_traversability import RobotPreset, load_robot_preset

    try:
        preset = load_robot_preset(config.robot)
    except FileNotFoundError as error:
        raise SettingsError(f"robot: {error}") from None
    data = preset.model_dump()
    data["geometric"] = merge(data["geometric"], config.geometry)
    return RobotPreset.model_validate(data)


def make_geometry(config: PipelineConfig):
    """GeometricTraversability for the configured robot."""
    from hybridtrav.geometric_traversability import GeometricTraversability

    return GeometricTraversability(robot_preset(config))


def make_footprint_checker(config: PipelineConfig):
    """The exact footprint check of the configured robot (used to validate planned paths)."""
    from hybridtrav.footprint_check import FootprintChecker

    return FootprintChecker(robot_preset(config))


def demo_model_path() -> Path:
    """The ERFNet model shipped in the package (trained on the synthetic world)."""
    return Path(str(resources.files("hybridtrav") / "models" / DEMO_MODEL))


def make_segmenter(config: PipelineConfig):
    """The TorchScript segmenter (the ``oracle`` and ``none`` kinds need no object: None)."""
    settings = config.segmentation
    if settings.kind != "torchscript":
        return None
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    path = Path(settings.model) if settings.model else demo_model_path()
    return TorchScriptSegmenter(path, device=settings.device)


def make_projector(config: PipelineConfig, camera: CameraCalibration):
    """A SemanticProjector for ``camera`` scaled to the segmentation mask size."""
    from hybridtrav import PinholeCamera
    from hybridtrav.semantic_projector import SemanticProjector, SemanticProjectorConfig

    width, height = config.segmentation.mask_size
    pinhole = PinholeCamera(camera.K, camera.width, camera.height, camera.distortion)
    if (camera.width, camera.height) != (width, height):
        pinhole = pinhole.scaled(width, height)
    defaults = SemanticProjectorConfig.from_yaml(
        Path(str(resources.files("hybridtrav") / "config" / "projection" / "default.yaml"))
    ).model_dump()
    projector_config = SemanticProjectorConfig.model_validate(merge(defaults, config.projection))
    return SemanticProjector(pinhole, cost_table=config.semantic_costs, config=projector_config)

"""Builds the pipeline's modules from its configuration (the one place that knows every module's config).

Each section of the PipelineConfig is already the module's own validated model (config/settings.py),
so building is construction only.
"""

from __future__ import annotations

from pathlib import Path

from hybridtrav.config.settings import PipelineConfig
from hybridtrav.pipeline.frame import CameraCalibration

DEMO_MODEL = "erfnet_demo.pt"


def make_mapper(config: PipelineConfig):
    """The ElevationMapper of the ``mapper`` section."""
    from hybridtrav.mapping.elevation_mapper import ElevationMapper

    return ElevationMapper(config.mapper)


def make_geometry(config: PipelineConfig):
    """GeometricTraversability for the configured robot."""
    from hybridtrav.geometry.traversability import GeometricTraversability

    return GeometricTraversability(config.robot_preset())


def make_footprint_checker(config: PipelineConfig):
    """The exact footprint check of the configured robot (its footprint_check policy)."""
    from hybridtrav.geometry.footprint_check import FootprintChecker

    return FootprintChecker(config.robot_preset())


def demo_model_path() -> Path:
    """The ERFNet model shipped in the package (trained on the synthetic world)."""
    return Path(__file__).resolve().parents[1] / "models" / DEMO_MODEL


def make_segmenter(config: PipelineConfig):
    """The segmenter of the ``segmentation`` section: a TorchScript network, the labels (oracle) or none."""
    from hybridtrav.segmentation.segmenter import NoSegmenter, OracleSegmenter

    settings = config.segmentation
    if settings.kind == "oracle":
        return OracleSegmenter()
    if settings.kind == "none":
        return NoSegmenter()
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    path = Path(settings.model) if settings.model else demo_model_path()
    return TorchScriptSegmenter(path, device=settings.device)


def make_projector(config: PipelineConfig, camera: CameraCalibration, size: tuple[int, int] | None = None):
    """A SemanticProjector for ``camera`` scaled to the segmentation mask size (or to ``size`` = (w, h),
    the class probabilities' resolution); it keeps class counts in the ``risk`` fusion mode."""
    from hybridtrav import PinholeCamera
    from hybridtrav.semantics.projector import SemanticProjector

    width, height = size or config.segmentation.mask_size
    pinhole = PinholeCamera(camera.K, camera.width, camera.height, camera.distortion)
    if (camera.width, camera.height) != (width, height):
        pinhole = pinhole.scaled(width, height)
    projection = config.projection
    if config.fusion.mode == "risk" and not projection.class_counts:
        projection = projection.model_copy(update={"class_counts": True})
    return SemanticProjector(pinhole, cost_table=config.semantic_costs, config=projection)


def segmenter_confusion(config: PipelineConfig) -> Path | None:
    """The measured confusion of the configured network (config/class_confusion_<model stem>.yaml, used
    only when it names this model file's sha1; docs/risk.md), or None (oracle, none, other models)."""
    import hashlib

    import yaml

    if config.segmentation.kind != "torchscript":
        return None
    model = Path(config.segmentation.model) if config.segmentation.model else demo_model_path()
    path = Path(__file__).resolve().parents[1] / "config" / f"class_confusion_{model.stem}.yaml"
    if not path.is_file() or not model.is_file():
        return None
    named = (yaml.safe_load(path.read_text()) or {}).get("model_sha1")
    return path if named == hashlib.sha1(model.read_bytes()).hexdigest() else None


def make_risk_fusion(config: PipelineConfig):
    """The RiskFusion of the ``fusion`` section (mode ``risk``): CVaR level, class prior, eq. 5 weights."""
    from hybridtrav.semantics.risk import RiskFusion

    fusion = config.fusion
    return RiskFusion(config.semantic_costs, fusion.prior, prior_strength=fusion.prior_strength,
                      cvar_alpha=fusion.cvar_alpha, alpha=fusion.alpha, beta=fusion.beta,
                      geometry=config.robot_preset().geometric, sigma_factor=config.mapper.bounds.sigma_factor,
                      confusion=segmenter_confusion(config))

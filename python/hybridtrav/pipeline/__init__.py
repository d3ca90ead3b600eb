"""The pipeline: one frame through mapping, segmentation and map generation; live mode; the runner; outputs."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.pipeline.pipeline": "Pipeline PipelineResult",
    "hybridtrav.pipeline.frame": "Frame CameraCalibration",
    "hybridtrav.pipeline.live": "LivePipeline",
    "hybridtrav.pipeline.runner": "replay run_frames RunSummary",
    "hybridtrav.pipeline.outputs": "RunOutputs",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)

"""The pipeline: one frame through mapping, segmentation and map generation; live mode; the runner; outputs."""

from hybridtrav import lazy_exports

_EXPORTS = {
    "Pipeline": "hybridtrav.pipeline.pipeline",
    "PipelineResult": "hybridtrav.pipeline.pipeline",
    "Frame": "hybridtrav.pipeline.frame",
    "CameraCalibration": "hybridtrav.pipeline.frame",
    "LivePipeline": "hybridtrav.pipeline.live",
    "replay": "hybridtrav.pipeline.runner",
    "run_frames": "hybridtrav.pipeline.runner",
    "RunSummary": "hybridtrav.pipeline.runner",
    "RunOutputs": "hybridtrav.pipeline.outputs",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

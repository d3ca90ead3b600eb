"""A three-frame simulated drive through the pipeline in risk mode (oracle segmenter), for the risk tests."""

from __future__ import annotations

from pathlib import Path


def small_risk_drive(folder: Path, seed: int):
    """(last grid, the projector's class evidence, the pipeline's RiskFusion) after 3 frames of world ``seed``."""
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.pipeline.pipeline import Pipeline
    from hybridtrav.pipeline.runner import run_frames
    from hybridtrav.sim import SimConfig, simulate_sequence

    simulate_sequence(folder, SimConfig(seed=seed, size=60, frames=3, width=160, height=100, workers=1))
    config = load_pipeline_config(None, {"segmentation": {"kind": "oracle"}, "fusion": {"mode": "risk"}},
                                  use_environment=False)
    pipeline = Pipeline(config)
    grid = run_frames(open_source(folder), pipeline, None, None).last.grid
    return grid, pipeline._projector.evidence, pipeline._risk

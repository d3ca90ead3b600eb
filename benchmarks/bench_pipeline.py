"""End-to-end replay speed of the pipeline on a simulated OS1-64 + camera stream, with per-stage times.

The stream: a simulated drive (world seed 5, 640x400 camera, 131,072-point OS1-64 scans) held in
memory, so the figure is the pipeline's own rate (frame loading from disk is reported beside it).
Segmenters: the oracle (ground-truth masks, no network) and ERFNet through the shipped TorchScript
CPU path (the demo model, or an untrained export of the same network when the model is missing:
the speed does not depend on the weights). The lower bound is the mapping stage alone.
"""

from __future__ import annotations

import statistics
import tempfile
import time
from pathlib import Path


def _stream(folder: Path, frames: int):
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.sim import SimConfig, simulate_sequence

    simulate_sequence(folder, SimConfig(seed=5, frames=frames))
    sequence = Rellis3DSequence(folder)
    start = time.perf_counter()
    loaded = list(sequence)
    return loaded, (time.perf_counter() - start) / len(loaded)


def _model(folder: Path) -> Path:
    from hybridtrav.pipeline.build import demo_model_path

    if demo_model_path().is_file():
        return demo_model_path()
    from hybridtrav.segmentation.erfnet import ERFNet
    from hybridtrav.segmentation.export import export_module

    return export_module(ERFNet(19), folder / "erfnet_untrained.pt", "erfnet", 320, 200)


def _replay(frames, kind: str, model: Path | None):
    from hybridtrav.pipeline.pipeline import Pipeline
    from hybridtrav.config.settings import load_pipeline_config

    overrides = {"segmentation": {"kind": kind, "model": str(model) if model else None}}
    pipeline = Pipeline(load_pipeline_config(overrides=overrides, use_environment=False))
    pipeline.process(frames[0])  # warm-up (model load, first allocations)
    stages: dict[str, list[float]] = {}
    start = time.perf_counter()
    for frame in frames[1:]:
        for stage, seconds in pipeline.process(frame).timings.items():
            stages.setdefault(stage, []).append(seconds)
    rate = (len(frames) - 1) / (time.perf_counter() - start)
    return rate, {k: statistics.median(v) for k, v in stages.items()}


def run(ctx) -> list[dict]:
    n = 8 if ctx.quick else 30
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        frames, load_time = _stream(Path(tmp) / "seq", n)
        model = _model(Path(tmp))
        for kind, target, label in (("oracle", ">= 10 frames/s", "oracle masks"),
                                    ("torchscript", ">= 5 frames/s", f"ERFNet ({model.name})")):
            rate, stages = _replay(frames, kind, model if kind == "torchscript" else None)
            rows.append({"figure": f"replay rate, {label}", "value": rate, "unit": "frames/s", "target": target,
                         "note": f"{n - 1} frames after warm-up, OS1-64 131k points + 640x400 mask, 40 m map at 0.1 m"})
            for stage, seconds in stages.items():
                if stage != "generation":
                    rows.append({"figure": f"  stage {stage} ({kind})", "value": 1000 * seconds, "unit": "ms",
                                 "note": "median per frame"})
        rows.append({"figure": "frame loading from disk (jpg + label png + .bin)", "value": 1000 * load_time,
                     "unit": "ms", "note": "not included in the replay rates"})
    return rows

"""Calibration and appearance-shift evaluation of the risk layers (issue 15, item 4; docs/risk.md).

* ``drive_for(seed, frames, appearance)``: a simulated drive cached on disk (``/tmp/hybridtrav_calib``
  by default), one per seed, frame count and appearance preset (``default`` | ``shift``; the shift
  changes only the images: LIDAR, poses and labels are those of the default drive of the same seed);
* ``CachingProbabilitySegmenter``: the shipped ERFNet's class probabilities cached per image (float16
  on disk), so a world costs the network once however often the fusion is re-run;
* ``reliability``: a reliability diagram (equal-width bins) and its expected calibration error.

Scoring follows evaluation/scoring.py and docs/lethal.md (see ``benchmarks/risk_calibration.py``).
"""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import numpy as np

CALIB_CACHE = Path("/tmp/hybridtrav_calib")
APPEARANCES = ("default", "shift")


def drive_for(seed: int, frames: int, appearance: str = "default", cache_dir: Path = CALIB_CACHE) -> Path:
    """The cached simulated drive of ``seed`` (simulated on first use, 2 worker processes)."""
    from hybridtrav.sim import SimConfig, simulate_sequence

    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed <= 0:
        raise ValueError(f"world seeds must be integers > 0 (0 is the demo's world), got {seed!r}")
    if appearance not in APPEARANCES:
        raise ValueError(f"appearance must be one of {APPEARANCES}, got {appearance!r}")
    folder = Path(cache_dir) / f"seed{int(seed):03d}_f{int(frames)}_{appearance}"
    marker = folder / ".complete"
    expected = json.dumps({"seed": int(seed), "frames": int(frames), "appearance": appearance})
    if marker.is_file() and marker.read_text() == expected:
        return folder
    simulate_sequence(folder, SimConfig(seed=int(seed), frames=int(frames), appearance=appearance, workers=2))
    marker.write_text(expected)
    return folder


class CachingProbabilitySegmenter:
    """Wraps a segmenter with ``segment_probabilities``; keeps mask + probabilities per image on disk
    (keyed by the image's bytes and the output size). Probabilities are stored as float16 and
    renormalised on reading (their sum then matches 1 within 1e-3, as the projector requires)."""

    def __init__(self, inner, folder: Path):
        self.inner, self.folder = inner, Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def segment(self, image: np.ndarray, output_size=None, *, labels=None) -> np.ndarray:
        return self.segment_probabilities(image, output_size, labels=labels).mask

    def segment_probabilities(self, image: np.ndarray, output_size=None, *, labels=None):
        from hybridtrav.segmentation.probabilities import ClassProbabilities

        key = hashlib.sha1(np.ascontiguousarray(image).tobytes()).hexdigest()[:20]
        size = f"_{output_size[0]}x{output_size[1]}" if output_size else ""
        path = self.folder / f"{key}{size}.npz"
        if path.is_file():
            with np.load(path, allow_pickle=False) as data:
                probabilities = data["probabilities"].astype(np.float32)
                probabilities /= probabilities.sum(axis=-1, keepdims=True)
                return ClassProbabilities(data["mask"], probabilities, data["channel_ids"])
        result = self.inner.segment_probabilities(image, output_size=output_size, labels=labels)
        partial = path.with_suffix(".part.npz")
        np.savez(partial, mask=result.mask, probabilities=result.probabilities.astype(np.float16),
                 channel_ids=np.asarray(result.channel_ids))
        partial.replace(path)
        return result


def reliability(probability: np.ndarray, outcome: np.ndarray, bins: int = 10) -> dict:
    """Reliability diagram of predicted ``probability`` against boolean ``outcome`` (same shape, 1-D):
    per equal-width bin the cells, mean prediction and observed frequency; ECE = sum over bins of
    (cells / all) * |mean prediction - observed frequency|."""
    probability = np.asarray(probability, dtype=np.float64).ravel()
    outcome = np.asarray(outcome, dtype=np.float64).ravel()
    if probability.shape != outcome.shape:
        raise ValueError(f"probability and outcome differ in size: {probability.size} vs {outcome.size}")
    if not np.isfinite(probability).all() or (probability < 0).any() or (probability > 1).any():
        raise ValueError("probabilities must be finite and lie in [0, 1]")
    edges = np.linspace(0.0, 1.0, bins + 1)
    index = np.clip(np.digitize(probability, edges) - 1, 0, bins - 1)
    rows, ece = [], 0.0
    for b in range(bins):
        inside = index == b
        n = int(inside.sum())
        if not n:
            continue
        mean_p, frequency = float(probability[inside].mean()), float(outcome[inside].mean())
        ece += n / len(probability) * abs(mean_p - frequency)
        rows.append({"bin": [float(edges[b]), float(edges[b + 1])], "cells": n, "mean_probability": mean_p,
                     "observed": frequency})
    return {"ece": float(ece), "cells": int(len(probability)), "bins": rows}


def run_risk_drive(sequence: Path, segmenter: str, robot: str = "warthog", overrides: dict | None = None,
                   confusion: bool = True):
    """Replay ``sequence`` in fusion mode ``risk`` with ``segmenter`` (``oracle`` | ``torchscript``, the
    latter behind ``CachingProbabilitySegmenter``); returns (last grid, class-count grid, body pose, config).
    ``confusion=False`` drops the network's measured confusion (pipeline/build.py segmenter_confusion)."""
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.pipeline.build import demo_model_path, make_segmenter
    from hybridtrav.pipeline.pipeline import Pipeline
    from hybridtrav.pipeline.runner import run_frames

    if segmenter not in ("oracle", "torchscript"):
        raise ValueError(f"segmenter must be 'oracle' or 'torchscript', got {segmenter!r}")
    settings = {"segmentation": {"kind": segmenter}, "fusion": {"mode": "risk"}, "robot": robot}
    for key, value in (overrides or {}).items():
        settings[key] = {**settings.get(key, {}), **value} if isinstance(value, dict) else value
    config = load_pipeline_config(None, settings, use_environment=False)
    inner = make_segmenter(config)
    if segmenter == "torchscript":
        model = Path(config.segmentation.model) if config.segmentation.model else demo_model_path()
        digest = hashlib.sha1(model.read_bytes()).hexdigest()[:12]
        inner = CachingProbabilitySegmenter(inner, Path(sequence) / f"probabilities_{model.stem}_{digest}")
    pipeline = Pipeline(config, segmenter=inner)
    if not confusion:
        pipeline._risk.confusion = None
    summary = run_frames(open_source(sequence), pipeline, None, None)
    if summary.last is None:
        raise ValueError(f"{sequence}: no frames")
    evidence = pipeline._projector.evidence if pipeline._projector is not None else summary.last.grid
    return summary.last.grid, evidence, summary.last.robot_pose(), config

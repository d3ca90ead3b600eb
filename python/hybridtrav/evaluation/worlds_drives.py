"""Drives for the multi-world evaluation: simulated once per seed and cached on disk, replayed through
the pipeline per segmenter, with the ERFNet masks cached per image (see ``evaluation/worlds.py``)."""

from __future__ import annotations

import json
import logging
from pathlib import Path

import numpy as np

log = logging.getLogger(__name__)

SEGMENTERS = ("oracle", "torchscript", "none")
DEFAULT_CACHE = Path("/tmp/hybridtrav_worlds")


def sequence_for(seed: int, frames: int, cache_dir: Path = DEFAULT_CACHE) -> Path:
    """The cached simulated drive of ``seed`` with ``frames`` frames (simulated on first use)."""
    from hybridtrav.sim import SimConfig, simulate_sequence

    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"world seeds must be integers >= 0, got {seed!r}")
    if seed == 0:
        raise ValueError("seed 0 is the demo's world, which the project was built around; evaluate other seeds")
    if not isinstance(frames, (int, np.integer)) or frames < 1:
        raise ValueError(f"frames must be an integer >= 1, got {frames!r}")
    folder = Path(cache_dir) / f"seed{int(seed):03d}_f{int(frames)}"
    marker = folder / ".complete"
    config = SimConfig(seed=int(seed), frames=int(frames), workers=2)
    expected = json.dumps({"seed": int(seed), "frames": int(frames)})
    if marker.is_file() and marker.read_text() == expected:
        return folder
    log.info("simulating world %d (%d frames) into %s", seed, frames, folder)
    simulate_sequence(folder, config)
    marker.write_text(expected)
    return folder


class CachingSegmenter:
    """Wraps a segmenter and keeps its masks on disk, keyed by the image's bytes: the network runs once
    per image of a cached drive (ERFNet costs seconds per frame on the 2-core machine), and a rerun
    after a change elsewhere (the truth, the geometry) reuses the masks."""

    def __init__(self, inner, folder: Path):
        self.inner, self.folder = inner, Path(folder)
        self.folder.mkdir(parents=True, exist_ok=True)

    def segment(self, image: np.ndarray, output_size=None, *, labels=None) -> np.ndarray:
        import hashlib

        import cv2

        key = hashlib.sha1(np.ascontiguousarray(image).tobytes()).hexdigest()[:20]
        path = self.folder / f"{key}_{output_size[0]}x{output_size[1]}.png" if output_size else self.folder / f"{key}.png"
        if path.is_file():
            mask = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)
            if mask is not None:
                return mask
        mask = self.inner.segment(image, output_size=output_size, labels=labels)
        partial = path.with_suffix(".part.png")
        cv2.imwrite(str(partial), mask)
        partial.replace(path)
        return mask


def segmenter_for(config, sequence: Path):
    """The configured segmenter; the TorchScript one behind a mask cache in the sequence folder."""
    import hashlib

    from hybridtrav.pipeline.build import demo_model_path, make_segmenter

    inner = make_segmenter(config)
    if config.segmentation.kind != "torchscript":
        return inner  # the oracle and geometry-only segmenters cost nothing to rerun
    model = Path(config.segmentation.model) if config.segmentation.model else demo_model_path()
    digest = hashlib.sha1(model.read_bytes()).hexdigest()[:12]
    return CachingSegmenter(inner, Path(sequence) / f"masks_{model.stem}_{digest}")


def cached_masks(sequence: Path) -> int:
    """How many ERFNet masks of the shipped model are cached for ``sequence`` (one per image)."""
    return sum(len(list(folder.glob("*x*.png"))) for folder in Path(sequence).glob("masks_*"))


def run_drive(sequence: Path, segmenter: str, robot: str = "warthog"):
    """Replay ``sequence`` through the pipeline with ``segmenter``; (last map, T_map_lidar, config)."""
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.pipeline import Pipeline
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.pipeline.runner import run_frames

    if segmenter not in SEGMENTERS:
        raise ValueError(f"segmenter must be one of {SEGMENTERS}, got {segmenter!r}")
    config = load_pipeline_config(None, {"segmentation": {"kind": segmenter}, "robot": robot}, use_environment=False)
    pipeline = Pipeline(config, segmenter=segmenter_for(config, sequence))
    summary = run_frames(open_source(sequence), pipeline, None, None)
    if summary.last is None:
        raise ValueError(f"{sequence}: no frames")
    return summary.last.grid, summary.last.robot_pose(), config  # the body pose (x, y, yaw)


def truth_of_world(seed: int, robot: str = "warthog"):
    """The world of ``seed`` and its truth under the current definition of lethal for ``robot``."""
    return world_truth(seed, robot)[0]


def world_truth(seed: int, robot: str = "warthog"):
    """(truth, true node heights) of world ``seed`` for ``robot`` (see ``truth_of_world``); the heights
    let the evaluation tell a miss the map could have seen from one it could not (worlds_misses.py)."""
    from hybridtrav.sim import generate_world
    from hybridtrav.sim.ground_truth import RobotLimits, traversability_truth

    world = generate_world(int(seed))
    truth = traversability_truth(world, RobotLimits.from_robot(robot, world.terrain.resolution))
    return truth, world.terrain.heights

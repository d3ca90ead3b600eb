"""The ERFNet shipped for the demo loads with torch.jit alone and segments an unseen synthetic frame."""

from __future__ import annotations

import numpy as np

from hybridtrav.pipeline.build import demo_model_path
from hybridtrav.segmentation.segmenter import TorchScriptSegmenter


def test_shipped_model_segments_a_held_out_world(tmp_path):
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.sim import SimConfig, simulate_sequence

    # World seed 7 was never used in training (seeds 1 and 2) or validation (3).
    simulate_sequence(tmp_path / "seq", SimConfig(seed=7, frames=1, workers=1))
    frame = Rellis3DSequence(tmp_path / "seq")[0]
    segmenter = TorchScriptSegmenter(demo_model_path())
    mask = segmenter.segment(frame.image, output_size=(640, 400))
    assert mask.shape == (400, 640) and mask.dtype == np.uint8
    labelled = frame.labels != 0
    accuracy = float((mask[labelled] == frame.labels[labelled]).mean())
    assert accuracy > 0.75  # measured 0.87 on this frame; 0.92 on the held-out test split

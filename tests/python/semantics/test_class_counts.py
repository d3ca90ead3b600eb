"""The projector's per-class counts and probability path; the oracle's one-hot; eq. 5 unchanged bit for bit."""

from __future__ import annotations

import hashlib

import numpy as np
import pytest

from hybridtrav import GridMap, PinholeCamera, SemanticProjector
from hybridtrav.layers import semantic_count_layer
from hybridtrav.segmentation.probabilities import ClassProbabilities
from hybridtrav.semantics.projector import SemanticProjectorConfig

GRASS, BUSH, SKY, VOID = 3, 19, 7, 0
COUNTING = SemanticProjectorConfig(occlusion=False, class_counts=True)


def camera() -> PinholeCamera:
    return PinholeCamera(np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]]), 101, 101)


def looking_along_x(height: float = 1.0) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
    T[:3, 3] = -T[:3, :3] @ [0.0, 0.0, height]
    return T


def flat_map() -> GridMap:
    grid = GridMap(length=(7.0, 5.0), resolution=1.0, center=(3.0, 0.0))
    grid.add_layer("elevation", 0.0)
    return grid


def at(grid: GridMap, layer: str, x: float = 4.0, y: float = 0.0) -> float:
    return float(np.array(grid[layer])[grid.index_of(x, y)])


def test_fifty_frames_of_one_class_count_like_the_top2_evidence():
    grid, mask = flat_map(), np.full((101, 101), GRASS, np.uint8)
    projector = SemanticProjector(camera(), config=COUNTING)
    assert GRASS in projector.counted_classes and SKY not in projector.counted_classes
    for _ in range(50):
        projector.update(grid, mask, looking_along_x())
    count = at(grid, semantic_count_layer(GRASS))
    assert count == pytest.approx(sum(0.9**k for k in range(50)), rel=1e-6)
    assert count == at(grid, "semantic_evidence")  # same float operations: bit for bit
    assert at(grid, semantic_count_layer(BUSH)) == 0.0


def test_counts_do_not_change_the_class_layers():
    masks = [np.full((101, 101), c, np.uint8) for c in (GRASS, GRASS, BUSH, GRASS, BUSH, BUSH, BUSH)]
    plain, counted = flat_map(), flat_map()
    p1 = SemanticProjector(camera(), config=SemanticProjectorConfig(occlusion=False))
    p2 = SemanticProjector(camera(), config=COUNTING)
    for mask in masks:
        p1.update(plain, mask, looking_along_x())
        p2.update(counted, mask, looking_along_x())
    for name in SemanticProjector.output_layers:
        np.testing.assert_array_equal(np.array(plain[name]), np.array(counted[name]), err_msg=name)


def test_oracle_one_hot_probabilities_equal_the_mask_path():
    mask = np.full((101, 101), GRASS, np.uint8)
    mask[60:, 40:] = BUSH
    mask[:50] = SKY
    probabilities, channels = ClassProbabilities(mask).one_hot()
    by_mask, by_probabilities = flat_map(), flat_map()
    projector = SemanticProjector(camera(), config=COUNTING)
    for _ in range(3):
        projector.update(by_mask, mask, looking_along_x())
        projector.update_probabilities(by_probabilities, probabilities, channels, looking_along_x())
    for name in projector.count_layers + ["semantic_class", "semantic_cost", "semantic_confidence"]:
        np.testing.assert_array_equal(np.array(by_mask[name]), np.array(by_probabilities[name]), err_msg=name)


def test_soft_observation_adds_its_probabilities():
    probabilities = np.zeros((101, 101, 3), np.float32)
    probabilities[..., 0], probabilities[..., 1] = 0.7, 0.3  # grass 0.7, bush 0.3 everywhere
    grid = flat_map()
    projector = SemanticProjector(camera(), config=COUNTING)
    projector.update_probabilities(grid, probabilities, [GRASS, BUSH, SKY], looking_along_x())
    projector.update_probabilities(grid, probabilities, [GRASS, BUSH, SKY], looking_along_x())
    assert at(grid, semantic_count_layer(GRASS)) == pytest.approx(0.7 * 1.9)
    assert at(grid, semantic_count_layer(BUSH)) == pytest.approx(0.3 * 1.9)
    assert at(grid, "semantic_confidence") == pytest.approx(0.7)
    assert at(grid, "semantic_class") == GRASS
    # a pixel that is mostly sky does not update, and 10 % void is renormalised away
    probabilities[..., 0], probabilities[..., 1], probabilities[..., 2] = 0.2, 0.1, 0.7
    stats = projector.update_probabilities(grid, probabilities, [GRASS, BUSH, SKY], looking_along_x())
    assert stats.updated == 0 and at(grid, semantic_count_layer(GRASS)) == pytest.approx(0.7 * 1.9)
    mixed = np.zeros((101, 101, 2), np.float32)
    mixed[..., 0], mixed[..., 1] = 0.9, 0.1
    fresh = flat_map()
    projector.update_probabilities(fresh, mixed, [GRASS, VOID], looking_along_x())
    assert at(fresh, semantic_count_layer(GRASS)) == pytest.approx(1.0)


@pytest.mark.parametrize("bad, message", [("nan", "finite"), ("sum", "sum to 1"), ("negative", "finite")])
def test_bad_probabilities_are_refused_and_nothing_is_written(bad, message):
    probabilities = np.zeros((101, 101, 2), np.float32)
    probabilities[..., 0] = 1.0
    if bad == "nan":
        probabilities[10, 20, 0] = np.nan
    elif bad == "sum":
        probabilities[10, 20, 1] = 0.5
    else:
        probabilities[10, 20] = (1.5, -0.5)
    grid = flat_map()
    projector = SemanticProjector(camera(), config=COUNTING)
    with pytest.raises(ValueError, match=message):
        projector.update_probabilities(grid, probabilities, [GRASS, BUSH], looking_along_x())
    assert "semantic_class" not in grid.layers or np.isnan(np.array(grid["semantic_class"])).all()


def test_probability_path_refusals():
    probabilities = np.zeros((101, 101, 1), np.float32) + 1.0
    with pytest.raises(ValueError, match="class_counts"):
        SemanticProjector(camera()).update_probabilities(flat_map(), probabilities, [GRASS], looking_along_x())
    projector = SemanticProjector(camera(), config=COUNTING)
    with pytest.raises(TypeError, match="float32"):
        projector.update_probabilities(flat_map(), probabilities.astype(np.float64), [GRASS], looking_along_x())
    with pytest.raises(ValueError, match="channels"):
        projector.update_probabilities(flat_map(), probabilities, [GRASS, BUSH], looking_along_x())
    with pytest.raises(ValueError, match="class id 2"):
        projector.update_probabilities(flat_map(), probabilities, [2], looking_along_x())


# sha256 of the float32 layers after two oracle frames of the real RELLIS-3D sample, computed with
# main's code at 635dd94 (before issue 15): eq. 5 and the one-hot path must stay bit for bit. The
# geometric and fused costs were recomputed once, at e212ef3 (the step filter follows docs/lethal.md
# rules 2 and 3: the map's step band was wrong) and again at 3ec2bf2 (the step reads the height
# nearest each cell centre beside the cell mean: docs/lethal.md fix 6); the semantic layers are 635dd94's.
MAIN_635DD94 = {
    "geometric_cost": "7cd4c1e8713300e918a4d57e61c092a0697da86c76dddc2cf68ff26559fbc6c9",
    "semantic_class": "e1923b45207e1d386080beabd08a859b9394238b82e8aa0fdf682bf96125ed04",
    "semantic_confidence": "8fe4e3ad852f7969a01d2d94264d408a950d9da83a315f58dfa883250b7fae10",
    "semantic_cost": "c06fd95ae58e30c64ab1bf9dfb9231d2bacf0aa65b3f30ea4a92a9209ae56957",
    "fused_cost": "eb5d462847e12d8279c85df85e740f98252bcd4118ec2654332acc77749fe414",
}


@pytest.mark.parametrize("mode", ["eq5", "risk"])
def test_eq5_bit_for_bit_on_the_rellis_frame(rellis_sample_dir, mode):
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.datasets.rellis3d_sequence import Rellis3DSequence
    from hybridtrav.pipeline.pipeline import Pipeline

    config = load_pipeline_config(overrides={"segmentation": {"kind": "oracle"}, "fusion": {"mode": mode}},
                                  use_environment=False)
    pipeline = Pipeline(config)
    frame = Rellis3DSequence(rellis_sample_dir)[0]
    for _ in range(2):
        result = pipeline.process(frame)
    for name, digest in MAIN_635DD94.items():
        layer = np.ascontiguousarray(np.array(result.grid[name]), dtype=np.float32)
        assert hashlib.sha256(layer.tobytes()).hexdigest() == digest, name
    if mode == "risk":
        risk = np.array(result.grid["risk_cost"])
        fused = np.array(result.grid["fused_cost"])
        np.testing.assert_array_equal(np.isfinite(risk), np.isfinite(fused))
        assert (risk[np.isfinite(risk)] >= np.array(result.grid["expected_cost"])[np.isfinite(risk)] - 1e-6).all()

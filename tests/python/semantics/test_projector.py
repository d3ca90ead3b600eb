"""hybridtrav.SemanticProjector from Python: hand-projected cells, occlusion, flicker, moves, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from hybridtrav import GridMap, PinholeCamera, SemanticProjector, ontology
from hybridtrav.semantics.projector import SemanticProjectorConfig

GRASS, TREE, SKY, FENCE, BUSH, PUDDLE = 3, 4, 7, 18, 19, 31


def camera() -> PinholeCamera:
    return PinholeCamera(np.array([[100.0, 0, 50], [0, 100, 50], [0, 0, 1]]), 101, 101)


def looking_along_x(height: float, x: float = 0.0) -> np.ndarray:
    """T_camera_map of a camera at (x, 0, height) looking along +x (optical z = map x, y = -map z)."""
    T = np.eye(4)
    T[:3, :3] = [[0, -1, 0], [0, 0, -1], [1, 0, 0]]
    T[:3, 3] = -T[:3, :3] @ [x, 0.0, height]
    return T


def flat_map() -> GridMap:
    grid = GridMap(length=(7.0, 5.0), resolution=1.0, center=(3.0, 0.0))  # centres x 0..6, y -2..2
    grid.add_layer("elevation", 0.0)
    return grid


def value(grid: GridMap, layer: str, x: float, y: float) -> float:
    return float(grid[layer][grid.index_of(x, y)])


def test_cells_projected_by_hand():
    grid = flat_map()
    mask = np.full((101, 101), GRASS, np.uint8)
    mask[75, 50] = BUSH  # cell (4, 0): camera (0, 1, 4) -> u = 50, v = 75
    mask[100, 0] = PUDDLE  # cell (2, 1): camera (-1, 1, 2) -> u = 0, v = 100
    projector = SemanticProjector(camera(), config=SemanticProjectorConfig(occlusion=False))
    stats = projector.update(grid, mask, looking_along_x(1.0))
    assert value(grid, "semantic_class", 4, 0) == BUSH
    assert value(grid, "semantic_cost", 4, 0) == pytest.approx(0.8)
    assert value(grid, "semantic_class", 2, 1) == PUDDLE
    assert value(grid, "semantic_cost", 2, 1) == pytest.approx(0.5)
    assert value(grid, "semantic_class", 3, 0) == GRASS
    assert value(grid, "semantic_confidence", 3, 0) == 1.0
    assert np.isnan(value(grid, "semantic_class", 1, -2))  # u = 250: outside the image
    assert stats.known_cells == 35 and stats.updated == stats.in_view
    assert set(SemanticProjector.output_layers) <= set(grid.layers)


def test_colour_mask_gives_the_same_classes():
    ids = np.full((101, 101), GRASS, np.uint8)
    ids[60:, :50] = BUSH
    a, b = flat_map(), flat_map()
    projector = SemanticProjector(camera())
    projector.update(a, ids, looking_along_x(1.0))
    projector.update(b, ontology.colorize(ids), looking_along_x(1.0))
    np.testing.assert_array_equal(a["semantic_class"], b["semantic_class"])
    assert (a["semantic_class"] == BUSH).any()


def wall_scene(height: float):
    grid = GridMap(length=(16.0, 8.0), resolution=0.1, center=(8.0, 0.0))
    grid.add_layer("elevation", 0.0)
    x = grid.position_of(0, 0)[0] + 0.1 * np.arange(grid.shape[1])
    elevation = grid["elevation"]
    elevation[:, (x > 4.99) & (x < 5.19)] = height
    down = (np.arange(101) - 50) / 100.0  # drop of the ray of each image row per metre forward
    at_wall = 1.0 - 5.0 * down
    rows = np.where((at_wall >= 0) & (at_wall <= height), FENCE, np.where(down > 0, GRASS, SKY)).astype(np.uint8)
    return grid, np.repeat(rows[:, None], 101, axis=1), x


def test_wall_leaves_the_grass_behind_it_unlabelled():
    grid, mask, x = wall_scene(2.0)
    projector = SemanticProjector(camera())
    stats = projector.update(grid, mask, looking_along_x(1.0))
    cls = grid["semantic_class"]
    in_front = (x > 2.0) & (x < 4.5)
    behind = x > 5.45
    assert (cls[:, in_front][~np.isnan(cls[:, in_front])] == GRASS).all()
    assert (cls[40, in_front] == GRASS).all()  # the row at y = 0
    assert (cls[:, (x > 4.99) & (x < 5.19)][40] == FENCE).all()
    assert np.isnan(cls[:, behind]).all()
    assert stats.occluded > 0
    # The z-buffer holds the wall's depth (~5 m) in the wall's pixels.
    assert projector.depth_buffer[45, 50] == pytest.approx(4.95, abs=0.06)
    # The paper's method (no occlusion): grass behind the wall takes the wall's label.
    naive, _, _ = wall_scene(2.0)
    SemanticProjector(camera(), config=SemanticProjectorConfig(occlusion=False)).update(naive, mask, looking_along_x(1.0))
    assert (naive["semantic_class"][40, behind & (x < 15)] == FENCE).mean() > 0.9


def test_flickering_mask_does_not_change_the_fused_class():
    grid = flat_map()
    projector = SemanticProjector(camera())
    grass = np.full((101, 101), GRASS, np.uint8)
    wrong = np.full((101, 101), BUSH, np.uint8)
    T = looking_along_x(1.0)
    for frame in range(20):
        projector.update(grid, wrong if frame == 12 else grass, T)
        seen = ~np.isnan(grid["semantic_class"])
        assert seen.any() and (grid["semantic_class"][seen] == GRASS).all(), frame
        assert (grid["semantic_cost"][seen] == np.float32(0.1)).all()
    confidence = value(grid, "semantic_confidence", 3, 0)
    # 20 observations with decay 0.9, the 13th wrong: confidence = 1 - 0.9^7 / sum_{k<20} 0.9^k
    assert confidence == pytest.approx(1 - 0.9**7 / sum(0.9**k for k in range(20)), rel=1e-5)
    # A persistent change is adopted: after 7 frames of bush the cells switch.
    for _ in range(7):
        projector.update(grid, wrong, T)
    assert value(grid, "semantic_class", 3, 0) == BUSH


def test_cells_keep_their_class_out_of_view_and_when_the_map_moves():
    grid = flat_map()
    projector = SemanticProjector(camera())
    mask = np.full((101, 101), GRASS, np.uint8)
    mask[75, 50] = BUSH
    projector.update(grid, mask, looking_along_x(1.0))
    assert value(grid, "semantic_class", 4, 0) == BUSH
    # Camera turned to the sky: nothing in view changes.
    projector.update(grid, np.full((101, 101), SKY, np.uint8), looking_along_x(1.0))
    assert value(grid, "semantic_class", 4, 0) == BUSH
    # The map moves 2 m along x: the bush cell keeps its class and evidence at the same world position.
    before = value(grid, "semantic_evidence", 4, 0)
    grid.move_to(5.0, 0.0)
    assert value(grid, "semantic_class", 4, 0) == BUSH
    assert value(grid, "semantic_evidence", 4, 0) == before
    assert np.isnan(value(grid, "semantic_class", 8, 0))  # newly exposed
    # Projecting right after a move (circular buffer not yet normalised) still addresses cells by
    # their world position: the one puddle pixel lands on cell (6, 0) and nowhere else.
    grid2 = flat_map()
    grid2.move_to(5.0, 0.0)  # centres x 2..8; x 7, 8 are new (NaN elevation, skipped)
    mask2 = np.full((101, 101), GRASS, np.uint8)
    mask2[67, 50] = PUDDLE  # cell (6, 0) seen from (0, 0, 1): v = 50 + 100 / 6 = 66.7 -> row 67
    projector.update(grid2, mask2, looking_along_x(1.0))
    cls = grid2["semantic_class"]
    assert value(grid2, "semantic_class", 6, 0) == PUDDLE
    assert (cls == PUDDLE).sum() == 1
    assert np.isnan(value(grid2, "semantic_class", 8, 0))


def test_refuses_bad_input():
    grid = flat_map()
    projector = SemanticProjector(camera())
    T = looking_along_x(1.0)
    with pytest.raises(ValueError, match=r"100 x 101 \(width x height\) but the camera images are 101 x 101"):
        projector.update(grid, np.full((101, 100), GRASS, np.uint8), T)
    with pytest.raises(TypeError, match="integer raw class ids"):
        projector.update(grid, np.full((101, 101), 3.0, np.float32), T)
    bad = np.full((101, 101), GRASS, np.uint8)
    bad[0, 0] = 2  # raw id 2 is not in the ontology
    with pytest.raises(ValueError, match=r"class ids with no cost and no no-update entry: \[2\]"):
        projector.update(grid, bad, T)
    assert "semantic_class" not in grid.layers  # nothing was written
    with pytest.raises(ValueError, match="outside the RELLIS-3D ontology"):
        projector.update(grid, np.full((101, 101, 3), 7, np.uint8), T)
    with pytest.raises(ValueError, match=r"class ids must lie in \[0, 255\]"):
        projector.update(grid, np.full((101, 101), 300, np.int32), T)
    with pytest.raises(ValueError, match="rigid transform"):
        projector.update(grid, np.full((101, 101), GRASS, np.uint8), np.diag([2.0, 1, 1, 1]))
    with pytest.raises(ValueError, match=r"shape \(4, 4\)"):
        projector.update(grid, np.full((101, 101), GRASS, np.uint8), np.eye(3))
    no_elevation = GridMap(length=(3.0, 3.0), resolution=1.0)
    with pytest.raises(ValueError, match="no elevation layer 'elevation'"):
        projector.update(no_elevation, np.full((101, 101), GRASS, np.uint8), T)
    with pytest.raises(TypeError, match="PinholeCamera"):
        SemanticProjector("camera")
    with pytest.raises(ValueError, match="evidence_decay"):
        SemanticProjectorConfig(evidence_decay=1.5)


def test_integer_masks_of_other_dtypes_are_accepted():
    a, b = flat_map(), flat_map()
    projector = SemanticProjector(camera())
    mask = np.full((101, 101), GRASS, np.uint8)
    mask[70:, :] = BUSH
    projector.update(a, mask, looking_along_x(1.0))
    projector.update(b, mask.astype(np.int64), looking_along_x(1.0))
    np.testing.assert_array_equal(a["semantic_class"], b["semantic_class"])


def test_shipped_config_preset_loads():
    from hybridtrav.semantics.projector import DEFAULT_CONFIG_PATH

    assert SemanticProjectorConfig.from_yaml(DEFAULT_CONFIG_PATH) == SemanticProjectorConfig()

"""Truth queries of the simulated world: heights, classes, feature geometry, determinism."""

from __future__ import annotations

import cv2
import numpy as np
import pytest
from hybridtrav.semantics import ontology
from hybridtrav.sim import Primitives, Terrain, World, flat_terrain, generate_world
from hybridtrav.sim.objects import BOX, CYLINDER, ELLIPSOID


@pytest.fixture(scope="module")
def big_world():
    return generate_world(0)


def test_bilinear_height_reproduces_a_plane_exactly():
    xs = np.arange(21) * 0.5
    gx, gy = np.meshgrid(xs, xs)
    plane = 0.3 * gx - 0.2 * gy + 1.5
    t = Terrain(plane, np.zeros(plane.shape, np.uint8), (0.0, 0.0), 0.5)
    rng = np.random.default_rng(1)
    x, y = rng.uniform(0, 10, 100), rng.uniform(0, 10, 100)
    np.testing.assert_allclose(t.height(x, y), 0.3 * x - 0.2 * y + 1.5, atol=1e-5)
    gxv, gyv = t.gradient(x, y)
    np.testing.assert_allclose(gxv, 0.3, atol=1e-5)
    np.testing.assert_allclose(gyv, -0.2, atol=1e-5)
    np.testing.assert_allclose(
        t.slope_deg(x, y), np.degrees(np.arctan(np.hypot(0.3, 0.2))), atol=1e-3
    )


def test_bilinear_height_between_four_nodes_by_hand():
    h = np.array([[0.0, 1.0], [2.0, 4.0]], dtype=np.float32)  # rows = y
    t = Terrain(h, np.zeros((2, 2), np.uint8), (10.0, 20.0), 1.0)
    # At (10.25, 20.5): along x on row 0: 0.25; on row 1: 2.5; halfway in y: 1.375.
    assert t.height(10.25, 20.5) == pytest.approx(1.375)


def test_bilinear_class_vote_by_hand():
    grass, mud = ontology.by_name("grass").raw_id, ontology.by_name("mud").raw_id
    c = np.array([[mud, grass], [grass, grass]], dtype=np.uint8)  # mud at node (0, 0) only
    t = Terrain(np.zeros((2, 2)), c, (0.0, 0.0), 1.0)
    # mud's weight (1 - x)(1 - y) beats grass's 1 - (1 - x)(1 - y) where (1 - x)(1 - y) > 1/2.
    assert int(t.ground_class(0.2, 0.2)) == mud  # 0.64
    assert int(t.ground_class(0.3, 0.3)) == grass  # 0.49
    assert int(t.ground_class(0.0, 0.29)) == mud and int(t.ground_class(0.0, 0.51)) == grass


def test_class_vote_and_obstacles_win():
    t = flat_terrain(10.0, 0.5, height=0.0, class_id=ontology.by_name("grass").raw_id)
    t.classes[10, 10] = ontology.by_name("mud").raw_id  # node at (0, 0)
    tree = ontology.by_name("tree").raw_id
    prims = Primitives.from_rows([(CYLINDER, tree, (2.0, 2.0, 1.0), (0.3, 0.3, 1.0), 0.0)])
    w = World(t, prims)
    assert int(w.class_at(0.1, -0.1)) == ontology.by_name("mud").raw_id  # mud weight 0.8 * 0.8
    assert int(w.class_at(0.3, 0.0)) == ontology.by_name("grass").raw_id
    assert int(w.class_at(2.0, 2.0)) == tree
    assert int(w.ground_class(2.0, 2.0)) == ontology.by_name("grass").raw_id
    assert w.surface_height[14, 14] == pytest.approx(2.0)


def test_high_canopy_is_not_an_obstacle_but_a_low_bush_is():
    t = flat_terrain(10.0, 0.1)
    rows = [
        (ELLIPSOID, ontology.by_name("tree").raw_id, (0.0, 0.0, 4.0), (2.0, 2.0, 1.5), 0.0),
        (ELLIPSOID, ontology.by_name("bush").raw_id, (3.0, 3.0, 0.3), (0.6, 0.6, 0.5), 0.0),
    ]
    w = World(t, Primitives.from_rows(rows))
    assert (
        int(w.class_at(0.5, 0.5)) == ontology.by_name("grass").raw_id
    )  # canopy underside at 2.5 m
    assert int(w.class_at(3.0, 3.0)) == ontology.by_name("bush").raw_id


def test_thin_fence_rail_still_marks_nodes():
    t = flat_terrain(10.0, 0.1)
    rail = (BOX, ontology.by_name("fence").raw_id, (0.03, 0.0, 0.5), (3.0, 0.02, 0.05), 0.3)
    w = World(t, Primitives.from_rows([rail]))
    assert (w.class_raster() == ontology.by_name("fence").raw_id).sum() >= 50


def test_same_seed_same_world_other_seed_differs():
    a, b, c = (
        generate_world(3, size=40.0),
        generate_world(3, size=40.0),
        generate_world(4, size=40.0),
    )
    np.testing.assert_array_equal(a.terrain.heights, b.terrain.heights)
    np.testing.assert_array_equal(a.terrain.classes, b.terrain.classes)
    np.testing.assert_array_equal(a.primitives.center, b.primitives.center)
    assert not np.array_equal(a.terrain.heights, c.terrain.heights)


def test_default_world_has_every_required_class(big_world):
    present = set(np.unique(big_world.class_raster()).tolist()) | set(
        big_world.primitives.class_id.tolist()
    )
    for name in (
        "grass",
        "dirt",
        "mud",
        "puddle",
        "water",
        "bush",
        "tree",
        "rubble",
        "asphalt",
        "concrete",
        "fence",
        "log",
        "person",
        "vehicle",
    ):
        assert ontology.by_name(name).raw_id in present, name
    x0, y0, x1, y1 = big_world.terrain.bounds
    assert x1 - x0 >= 200.0 and y1 - y0 >= 200.0


def test_default_world_slopes_span_flat_to_steep(big_world):
    g = np.linspace(-95, 95, 400)
    slope = big_world.terrain.slope_deg(*np.meshgrid(g, g))
    assert (slope < 2.0).mean() > 0.05
    hill = next(f for f in big_world.features if f["name"] == "steep_hill")
    gx, gy = np.meshgrid(
        np.linspace(hill["x"] - 25, hill["x"] + 25, 300),
        np.linspace(hill["y"] - 25, hill["y"] + 25, 300),
    )
    assert big_world.terrain.slope_deg(gx, gy).max() > 35.0


def test_ledges_have_their_step_heights(big_world):
    ledges = [f for f in big_world.features if f["name"] == "ledge"]
    assert sorted(f["step"] for f in ledges) == [0.1, 0.2, 0.3, 0.4, 0.5]
    for f in ledges:
        top = big_world.height(f["x"], f["y"])
        ring = np.linspace(0, 2 * np.pi, 64, endpoint=False)
        # Just outside the 3.5 m block (at 2.6 m from the centre along the diagonal, 1.8..2.5 along axes):
        outside = big_world.height(f["x"] + 2.6 * np.cos(ring), f["y"] + 2.6 * np.sin(ring))
        assert np.median(top - outside) == pytest.approx(f["step"], abs=0.08)


def test_puddles_are_flat_and_below_their_surroundings(big_world):
    puddle = ontology.by_name("puddle").raw_id
    t = big_world.terrain
    for f in (f for f in big_world.features if f["name"] == "puddle"):
        j = round((f["y"] - t.origin[1]) / t.resolution)
        i = round((f["x"] - t.origin[0]) / t.resolution)
        win = (slice(j - 40, j + 41), slice(i - 40, i + 41))
        inside = t.classes[win] == puddle
        assert inside.sum() > 50
        h = t.heights[win]
        assert np.ptp(h[inside]) < 1e-4  # flat surface
        near = cv2.dilate(inside.astype(np.uint8), np.ones((11, 11), np.uint8)).astype(bool)
        ring = near & ~inside  # ground within 0.5 m of the edge
        assert np.all(h[ring] >= h[inside].max() - 1e-4)  # nothing around is lower
        assert np.median(h[ring]) > h[inside].max() + 0.01  # banks rise to 4 cm above the surface


def test_bad_inputs_are_refused():
    with pytest.raises(ValueError, match="seed"):
        generate_world(-1)
    with pytest.raises(ValueError, match="size"):
        generate_world(0, size=5.0)
    with pytest.raises(ValueError, match="shape"):
        Terrain(np.zeros((3, 3)), np.zeros((2, 2), np.uint8), (0, 0), 0.1)
    with pytest.raises(ValueError, match="half sizes"):
        Primitives.from_rows([(BOX, 8, (0, 0, 0), (1, 0, 1), 0.0)])


def test_public_names_resolve():
    from hybridtrav import sim

    assert sorted(sim.__all__) == sorted(sim._LAZY)
    for name in sim.__all__:
        assert getattr(sim, name) is not None
    with pytest.raises(AttributeError):
        sim.no_such_name  # noqa: B018

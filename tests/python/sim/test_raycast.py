"""Ray casting against the terrain surface and the obstacle primitives, checked against references."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav.semantics import ontology
from hybridtrav.sim import Primitives, Terrain, World, flat_terrain
from hybridtrav.sim.noise import fractal_field
from hybridtrav.sim.objects import BOX, CYLINDER, ELLIPSOID
from sim_reference import march

TREE, FENCE, BUSH = (ontology.by_name(n).raw_id for n in ("tree", "fence", "bush"))


def _rough_world(seed: int = 5) -> World:
    rng = np.random.default_rng(seed)
    n = 301
    h = fractal_field(rng, (n, n), 80, 4) * 0.8 + fractal_field(rng, (n, n), 3, 1) * 0.05
    h[150:170, 100:120] += 0.4  # a ledge
    return World(Terrain(h, np.full((n, n), 3, np.uint8), (-15.0, -15.0), 0.1))


def test_ground_hits_match_a_scalar_reference_marcher():
    world = _rough_world()
    rng = np.random.default_rng(0)
    origin = np.array([0.0, 0.0, float(world.height(0.0, 0.0)) + 1.2])
    az = rng.uniform(-np.pi, np.pi, 150)
    el = np.radians(rng.uniform(-40, 5, 150))
    dirs = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)], 1)
    hits = world.raycast(origin, dirs, 25.0)
    agree = 0
    for k in range(len(dirs)):
        t_ref, _kind, _ = march(world, origin, dirs[k], 25.0, step=0.002)
        if t_ref is None:
            agree += not hits.hit[k]
        else:
            agree += bool(hits.hit[k]) and abs(hits.t[k] - t_ref) < 0.01
    assert agree >= 0.98 * len(dirs)
    # Every hit lies on the true surface.
    p = hits.points[hits.hit]
    np.testing.assert_allclose(p[:, 2], world.height(p[:, 0], p[:, 1]), atol=1e-4)


def test_vertical_and_horizontal_rays_on_a_flat_plane():
    world = World(flat_terrain(20.0, 0.1, height=1.25))
    down = world.raycast(np.array([0.3, -0.7, 4.0]), np.array([[0.0, 0.0, -1.0]]), 10.0)
    assert down.t[0] == pytest.approx(2.75, abs=1e-4)
    np.testing.assert_allclose(down.normal[0], [0, 0, 1], atol=1e-9)
    level = world.raycast(
        np.array([0.0, 0.0, 2.0]), np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]), 50.0
    )
    assert not level.hit.any()
    slant = world.raycast(
        np.zeros(3) + [0, 0, 2.25], np.array([[np.sqrt(0.5), 0.0, -np.sqrt(0.5)]]), 50.0
    )
    assert slant.t[0] == pytest.approx(np.sqrt(2.0), abs=1e-4)
    short = world.raycast(np.array([0.0, 0.0, 4.0]), np.array([[0.0, 0.0, -1.0]]), 2.0)
    assert not short.hit[0]


def test_primitive_hits_are_exact_and_stop_the_ray():
    rows = [
        (CYLINDER, TREE, (5.0, 0.0, 2.0), (0.5, 0.5, 2.0), 0.0),  # trunk from z 0 to 4
        (BOX, FENCE, (0.0, 5.0, 1.0), (2.0, 0.1, 1.0), 0.0),  # wall, near face at y = 4.9
        (ELLIPSOID, BUSH, (0.0, -6.0, 1.0), (1.0, 2.0, 1.0), 0.0),  # near point at y = -4
    ]
    world = World(flat_terrain(30.0, 0.1), Primitives.from_rows(rows))
    o = np.array([0.0, 0.0, 1.0])
    dirs = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, -1.0, 0]])
    hits = world.raycast(o, dirs, 50.0)
    np.testing.assert_allclose(hits.t, [4.5, 4.9, 4.0], atol=1e-9)
    assert hits.class_id.tolist() == [TREE, FENCE, BUSH]
    np.testing.assert_allclose(hits.normal, [[-1, 0, 0], [0, -1, 0], [0, 1, 0]], atol=1e-9)
    # The top cap of the trunk, seen from above.
    top = world.raycast(np.array([5.1, 0.0, 9.0]), np.array([[0.0, 0.0, -1.0]]), 50.0)
    assert top.t[0] == pytest.approx(5.0) and top.class_id[0] == TREE
    # Yawed box: a wall at 45 degrees (thin local y axis = (-1, 1)/sqrt 2), hit along its normal
    # from 2 m away: the near face is 2 - 0.1 = 1.9 m ahead.
    yawed = World(
        flat_terrain(30.0, 0.1),
        Primitives.from_rows([(BOX, FENCE, (2.0, 2.0, 1.0), (3.0, 0.1, 1.0), np.pi / 4)]),
    )
    axis_y = np.array([-np.sqrt(0.5), np.sqrt(0.5), 0.0])
    start = np.array([2.0, 2.0, 1.0]) + 2.0 * axis_y
    oblique = yawed.raycast(start, -axis_y[None, :], 20.0)
    assert oblique.t[0] == pytest.approx(1.9, abs=1e-9)
    np.testing.assert_allclose(oblique.normal[0], axis_y, atol=1e-9)


def test_per_ray_origins_give_the_same_hits_as_one_origin():
    rows = [
        (ELLIPSOID, BUSH, (3.0, 1.0, 0.5), (1.0, 1.0, 0.8), 0.3),
        (CYLINDER, TREE, (-2.0, 2.0, 1.5), (0.3, 0.3, 1.5), 0.0),
    ]
    world = World(_rough_world().terrain, Primitives.from_rows(rows))
    rng = np.random.default_rng(2)
    d = rng.normal(size=(500, 3))
    d[:, 2] = -np.abs(d[:, 2])
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    o = np.array([0.0, 0.0, 2.5])
    a = world.raycast(o, d, 30.0)
    b = world.raycast(np.tile(o, (500, 1)), d, 30.0)
    np.testing.assert_allclose(a.t, b.t)
    np.testing.assert_array_equal(a.class_id, b.class_id)
    assert (a.class_id == BUSH).any() and (a.class_id == TREE).any()


def test_bad_rays_are_refused():
    world = World(flat_terrain(10.0, 0.1))
    with pytest.raises(ValueError, match="unit"):
        world.raycast(np.zeros(3), np.array([[0.0, 0.0, -2.0]]), 5.0)
    with pytest.raises(ValueError, match="origins"):
        world.raycast(np.zeros((2, 3)), np.array([[0.0, 0.0, -1.0]]), 5.0)


def test_grazing_rays_do_not_step_over_a_thin_spike():
    t = flat_terrain(20.0, 0.1, height=0.0)
    t.heights[100, 130] = 1.0  # one node at (3.0, 0.0) raised 1 m: a 0.2 m wide pyramid-like spike
    world = World(t)
    o = np.array([0.0, 0.0, 0.9])
    # Nearly level rays that pass the spike's top (height 1 - 10 r near the node) at various offsets.
    ys = np.linspace(-0.0115, 0.0115, 24)  # half-millimetre offsets: no ray exactly tangent
    d = np.stack([np.full_like(ys, 3.0), ys, np.full_like(ys, 0.02)], 1)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    hits = world.raycast(o, d, 20.0)
    for k in range(len(d)):
        t_ref, _kind, _ = march(world, o, d[k], 20.0, step=0.0005)
        assert (t_ref is None) == (not hits.hit[k])
        if t_ref is not None:
            assert hits.t[k] == pytest.approx(t_ref, abs=2e-3)
    assert hits.hit.sum() == 16  # the rays within 8 mm of the tip clip it: |y| < 0.008


def test_grid_shared_approach_gives_the_same_hits():
    from hybridtrav.sim import generate_world, os1_64

    world = generate_world(4, size=60.0)
    o = np.array([0.0, 0.0, float(world.height(0.0, 0.0)) + 1.0])
    d = os1_64().directions()
    plain = world.raycast(o, d, 60.0)
    shared = world.raycast(o, d, 60.0, grid=(2048, 64))
    np.testing.assert_allclose(
        np.where(plain.hit, plain.t, -1), np.where(shared.hit, shared.t, -1), atol=1e-4
    )
    np.testing.assert_array_equal(plain.class_id, shared.class_id)

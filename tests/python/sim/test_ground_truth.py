"""Ground-truth traversability: semantic lethality, slope and step limits, worked on small worlds."""

from __future__ import annotations

import numpy as np
import pytest
from hybridtrav.semantics import ontology
from hybridtrav.sim import (
    Primitives,
    RobotLimits,
    Terrain,
    World,
    flat_terrain,
    traversability_truth,
)
from hybridtrav.sim.objects import CYLINDER, ELLIPSOID

GRASS = ontology.by_name("grass").raw_id


def _plane(slope_deg: float) -> World:
    xs = np.arange(101) * 0.1
    gx, _gy = np.meshgrid(xs, xs)
    h = np.tan(np.radians(slope_deg)) * gx
    return World(Terrain(h, np.full(gx.shape, GRASS, np.uint8), (0.0, 0.0), 0.1))


def test_flat_grass_costs_its_semantic_cost():
    truth = traversability_truth(World(flat_terrain(10.0, 0.1)))
    assert not truth.lethal.any()
    np.testing.assert_allclose(truth.cost, 0.1)  # grass in semantic_costs.yaml
    assert truth.at(0.0, 0.0) == pytest.approx(0.1)
    assert np.isnan(truth.at(100.0, 0.0))


def test_slope_limit():
    assert not traversability_truth(_plane(25.0)).lethal.any()
    steep = traversability_truth(_plane(35.0))
    assert steep.lethal[
        5:-5, 5:-5
    ].all()  # the border rows use one-sided (edge-replicated) differences
    np.testing.assert_allclose(steep.slope_deg[5:-5, 5:-5], 35.0, atol=1e-3)


def test_step_limit_marks_the_edge_of_a_ledge_only():
    t = flat_terrain(10.0, 0.1)
    t.heights[:, 60:] = 0.3  # a 0.3 m step at x = 1.0 m (node column 60)
    truth = traversability_truth(World(t), RobotLimits(max_slope_deg=89.0, max_step_m=0.25))
    edge = truth.lethal[50]
    assert edge[59] and edge[60] and not edge[55] and not edge[65]
    assert truth.step_m[50, 60] == pytest.approx(0.3, abs=1e-6)
    low = traversability_truth(World(t), RobotLimits(max_slope_deg=89.0, max_step_m=0.35))
    assert not low.lethal.any()


def test_obstacles_in_the_height_band_are_lethal_bush_is_costly():
    rows = [
        (CYLINDER, ontology.by_name("tree").raw_id, (2.0, 2.0, 2.0), (0.3, 0.3, 2.0), 0.0),
        (ELLIPSOID, ontology.by_name("bush").raw_id, (-2.0, -2.0, 0.3), (0.8, 0.8, 0.6), 0.0),
    ]
    truth = traversability_truth(World(flat_terrain(10.0, 0.1), Primitives.from_rows(rows)))
    assert truth.at(2.0, 2.0) == 1.0
    assert truth.at(-2.0, -2.0) == pytest.approx(0.8)  # bush: cost 0.8, not lethal
    assert truth.lethal.sum() == (truth.class_id == ontology.by_name("tree").raw_id).sum()


def test_limits_are_validated():
    with pytest.raises(ValueError, match="max_step_m"):
        RobotLimits(max_step_m=0.0)

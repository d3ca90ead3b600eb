"""The layer names of hybridtrav.layers are the names the C++ core writes."""

from __future__ import annotations

import numpy as np

from hybridtrav import ElevationMapper, GeometricTraversability, GridMap, SemanticProjector, layers


def test_projector_map_layers_are_its_first_output_layers():
    assert SemanticProjector.output_layers[: len(layers.SEMANTIC_MAP_LAYERS)] == layers.SEMANTIC_MAP_LAYERS
    assert SemanticProjector.map_layers == layers.SEMANTIC_MAP_LAYERS


def test_geometry_writes_the_named_layers():
    grid = GridMap(length=(2.0, 2.0), resolution=0.1, center=(0.0, 0.0))
    grid.add_layer(layers.ELEVATION, 0.0)
    GeometricTraversability().compute(grid)
    assert {layers.SLOPE, layers.ROUGHNESS, layers.STEP_HEIGHT, layers.GEOMETRIC_COST} <= set(grid.layers)
    assert np.nanmax(np.array(grid[layers.GEOMETRIC_COST])) == 0.0  # flat ground


def test_mapper_writes_the_named_layers():
    names = set(ElevationMapper().map.layers)
    assert {layers.ELEVATION, layers.VARIANCE, layers.LOWER_BOUND, layers.UPPER_BOUND, layers.FUSED_ELEVATION} <= names

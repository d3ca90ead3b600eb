"""The semantic cost table: seed values, lookup tables and refusals of malformed tables."""

from __future__ import annotations

import math

import numpy as np
import pytest

from hybridtrav.semantics import ontology
from hybridtrav.semantics.costs import SemanticCostTable, default_cost_table, load_semantic_costs


def test_seed_values_and_lookup():
    table = default_cost_table()
    assert table.cost_of("grass") == 0.1
    assert table.cost_of("puddle") == 0.5  # the seed's "water 0.5"
    assert table.cost_of("bush") == 0.8
    for lethal in ("rubble", "tree", "fence"):
        assert table.cost_of(lethal) == 1.0
    assert table.no_update == {"void", "sky"}
    assert table.no_update_raw_ids == ontology.NO_UPDATE_RAW_IDS
    lut = table.cost_lookup()
    assert lut.shape == (256,) and lut.dtype == np.float32
    assert lut[3] == np.float32(0.1) and lut[19] == np.float32(0.8) and lut[31] == 0.5
    assert math.isnan(lut[0]) and math.isnan(lut[7]) and math.isnan(lut[2]) and math.isnan(lut[255])
    mask = table.no_update_mask()
    assert mask.dtype == np.bool_ and set(np.flatnonzero(mask)) == {0, 7}
    with pytest.raises(KeyError, match="sky"):
        table.cost_of("sky")


def test_every_class_is_covered_exactly_once():
    table = default_cost_table()
    names = {c.name for c in ontology.CLASSES}
    assert set(table.costs) | table.no_update == names
    assert not set(table.costs) & table.no_update


def _write(tmp_path, text):
    path = tmp_path / "costs.yaml"
    path.write_text(text)
    return path


def _full_costs(**overrides):
    costs = {c.name: 0.5 for c in ontology.CLASSES if c.raw_id not in ontology.NO_UPDATE_RAW_IDS}
    costs.update(overrides)
    return costs


@pytest.mark.parametrize(
    "costs, no_update, message",
    [
        (_full_costs(grass=1.5), ["void", "sky"], r"cost of 'grass' must lie in \[0, 1\]"),
        (_full_costs(grass=-0.1), ["void", "sky"], r"must lie in \[0, 1\]"),
        (_full_costs(grass=float("nan")), ["void", "sky"], "must be a number"),
        (_full_costs(grass=True), ["void", "sky"], "must be a number"),
        (_full_costs(lava=0.9), ["void", "sky"], "unknown class 'lava'"),
        (_full_costs(), ["void", "sky", "cloud"], "unknown class 'cloud'"),
        ({k: v for k, v in _full_costs().items() if k != "mud"}, ["void", "sky"], r"\['mud'\] have neither"),
        (_full_costs(sky=0.0), ["void"], "must be under no_update"),
        (_full_costs(), ["void", "sky", "grass"], "also listed under no_update"),
    ],
)
def test_refuses_bad_tables(costs, no_update, message):
    with pytest.raises(ValueError, match=message):
        SemanticCostTable(costs=costs, no_update=frozenset(no_update))


def test_yaml_errors_name_the_file(tmp_path):
    with pytest.raises(FileNotFoundError, match="not found"):
        load_semantic_costs(tmp_path / "missing.yaml")
    bad = _write(tmp_path, "costs: [1, 2\n")
    with pytest.raises(ValueError, match="costs.yaml: not valid YAML"):
        load_semantic_costs(bad)
    with pytest.raises(ValueError, match="'costs' mapping"):
        load_semantic_costs(_write(tmp_path, "grass: 0.1\n"))
    text = "costs:\n" + "".join(f"  {k}: {v}\n" for k, v in _full_costs(bush=2).items()) + "no_update: [void, sky]\n"
    with pytest.raises(ValueError, match=r"costs.yaml: cost of 'bush' must lie in \[0, 1\]"):
        load_semantic_costs(_write(tmp_path, text))
    with pytest.raises(ValueError, match="unexpected keys"):
        load_semantic_costs(_write(tmp_path, text.replace("bush: 2", "bush: 0.8") + "extra: 1\n"))


def test_ontology_colours_are_unique():
    # colors_to_raw relies on it; a duplicated colour would silently merge two classes.
    colours = [c.rgb for c in ontology.CLASSES]
    assert len(set(colours)) == len(colours)

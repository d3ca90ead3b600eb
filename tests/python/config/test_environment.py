"""Environment overrides: parsing, the allow-list of other variables, and misspelt variables refused by name."""

from __future__ import annotations

import pytest

from hybridtrav.config.environment import environment_overrides
from hybridtrav.config.loading import SettingsError
from hybridtrav.config.settings import load_pipeline_config


def test_environment_overrides_parse_values():
    env = {"HYBRIDTRAV_FUSION__ALPHA": "0.7", "HYBRIDTRAV_MAP__LENGTH": "[20, 30]", "HYBRIDTRAV_RELLIS_SAMPLE": "/x",
           "OTHER__X": "1"}
    assert environment_overrides(env) == {"fusion": {"alpha": 0.7}, "map": {"length": [20, 30]}}
    with pytest.raises(SettingsError, match="empty section"):
        environment_overrides({"HYBRIDTRAV_FUSION____ALPHA": "1"})


@pytest.mark.parametrize("name", ["HYBRIDTRAV_FUSION_ALPHA", "HYBRIDTRAV_FUSION__ALHPA", "HYBRIDTRAV_FUSIN__ALPHA",
                                  "HYBRIDTRAV_MAPPER__FUSION__SLOPE_PRIOT"])
def test_misspelt_variables_are_refused_by_name(monkeypatch, name):
    monkeypatch.setenv(name, "0.7")
    with pytest.raises(SettingsError, match=name):
        load_pipeline_config()


def test_variables_that_are_not_settings_are_allowed(monkeypatch):
    monkeypatch.setenv("HYBRIDTRAV_RELLIS_SAMPLE", "/somewhere")
    monkeypatch.setenv("HYBRIDTRAV_FUZZ_SCRATCH", "/tmp/x")
    monkeypatch.setenv("HYBRIDTRAV_FUSION__ALPHA", "0.7")
    monkeypatch.setenv("HYBRIDTRAV_MAPPER__FUSION__SLOPE_PRIOR", "0.2")
    monkeypatch.setenv("HYBRIDTRAV_OUTPUTS__BAGS", "[ros1]")
    config = load_pipeline_config()
    assert config.fusion.alpha == 0.7 and config.mapper.fusion.slope_prior == 0.2 and config.outputs.bags == ["ros1"]


def test_one_underscore_suggests_the_setting(monkeypatch):
    monkeypatch.setenv("HYBRIDTRAV_FUSION_ALPHA", "0.7")
    with pytest.raises(SettingsError) as caught:
        load_pipeline_config()
    assert str(caught.value) == ("environment variable HYBRIDTRAV_FUSION_ALPHA is not a setting; did you mean "
                                 "HYBRIDTRAV_FUSION__ALPHA (two underscores between section and field)?")
    monkeypatch.delenv("HYBRIDTRAV_FUSION_ALPHA")
    monkeypatch.setenv("HYBRIDTRAV_SEMANTIC_COSTS_X", "1")  # the longest matching section is suggested
    with pytest.raises(SettingsError, match="did you mean HYBRIDTRAV_SEMANTIC_COSTS__X"):
        load_pipeline_config()

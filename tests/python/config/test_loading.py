"""Settings files: merging, parsing and clear refusals."""

from __future__ import annotations

import pytest

from hybridtrav.config.loading import SettingsError, load_yaml, merge, preset_path


def test_merge_is_recursive():
    base = {"fusion": {"alpha": 0.5, "beta": 0.5}, "map": {"resolution": 0.1}}
    assert merge(base, {"fusion": {"alpha": 0.7}}) == {"fusion": {"alpha": 0.7, "beta": 0.5}, "map": {"resolution": 0.1}}


def test_load_yaml_refuses_bad_files(tmp_path):
    with pytest.raises(SettingsError, match="not found"):
        load_yaml(tmp_path / "missing.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("fusion: [1, 2\n")
    with pytest.raises(SettingsError, match="not valid YAML"):
        load_yaml(bad)
    listy = tmp_path / "list.yaml"
    listy.write_text("- 1\n- 2\n")
    with pytest.raises(SettingsError, match="mapping at the top"):
        load_yaml(listy)
    (tmp_path / "empty.yaml").write_text("")
    assert load_yaml(tmp_path / "empty.yaml") == {}


def test_unknown_preset_lists_choices():
    with pytest.raises(KeyError, match="no shipped nothing preset"):
        preset_path("nothing", "x")


def test_validation_errors_read_as_one_line_per_problem():
    from hybridtrav.config.settings import load_pipeline_config

    with pytest.raises(SettingsError) as caught:
        load_pipeline_config(overrides={"fusion": {"alpha": -1}, "mapper": {"resolutoin": 0.2},
                                        "segmentation": {"kind": "erfnet"}}, use_environment=False)
    message = str(caught.value)
    assert message == ("invalid pipeline configuration: mapper.resolutoin: not a setting (`hybridtrav dump-config` "
                       "prints every setting); segmentation.kind: input should be 'oracle', 'torchscript' or "
                       "'none' (got 'erfnet'); fusion.alpha: input should be greater than or equal to 0 (got -1)")

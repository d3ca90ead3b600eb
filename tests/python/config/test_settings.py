"""The pipeline configuration: every section typed, unknown keys refused, the dump loads back equal."""

from __future__ import annotations

import json

import pytest
import yaml

from hybridtrav.config.loading import SettingsError
from hybridtrav.config.settings import PipelineConfig, load_pipeline_config


def test_dump_loads_back_equal(tmp_path):
    config = load_pipeline_config(use_environment=False)
    dumped = yaml.safe_load(yaml.safe_dump(json.loads(config.model_dump_json()), sort_keys=False))
    # every setting of every section is printed, the module sections included
    assert dumped["mapper"]["preprocessing"]["max_height"] == 0.45  # from the pipeline preset
    assert dumped["mapper"]["sensor"]["type"] == "laser"  # from config/mapper.yaml
    assert dumped["geometry"]["critical_roughness"] == 0.10  # from the warthog preset
    assert dumped["projection"]["evidence_decay"] == 0.9
    path = tmp_path / "dump.yaml"
    path.write_text(yaml.safe_dump(dumped, sort_keys=False))
    assert load_pipeline_config(path, use_environment=False) == config


def test_planner_footprint_comes_from_the_robot():
    # the planner searches with the robot's rectangle itself (no disc), and its turning radius
    warthog = load_pipeline_config(use_environment=False).planner
    assert (warthog.footprint_length, warthog.footprint_width, warthog.min_turning_radius) == (1.52, 1.38, 1.0)
    small = load_pipeline_config(overrides={"robot": "small_wheeled"}, use_environment=False)
    assert (small.planner.footprint_length, small.planner.footprint_width) == (0.51, 0.43)
    assert small.planner.min_turning_radius == 0.5 and small.planner.in_place_rotation is True
    explicit = load_pipeline_config(overrides={"planner": {"footprint_width": 0.8}}, use_environment=False)
    assert (explicit.planner.footprint_length, explicit.planner.footprint_width) == (1.52, 0.8)


@pytest.mark.parametrize("section", [{"mapper": {"resolutoin": 0.2}}, {"geometry": {"critical_slop": 0.3}},
                                     {"projection": {"min_dept": 1.0}}, {"planner": {"radius": 1.0}}])
def test_unknown_keys_are_refused_at_load(section):
    key = next(iter(next(iter(section.values()))))
    with pytest.raises(SettingsError, match=key):
        load_pipeline_config(overrides=section, use_environment=False)


def test_sections_override_the_module_defaults():
    config = PipelineConfig(mapper={"resolution": 0.2}, geometry={"critical_step": 0.3})
    assert config.mapper.resolution == 0.2 and config.mapper.length_x == 40.0
    assert config.geometry.critical_step == 0.3 and config.geometry.critical_roughness == 0.10
    with pytest.raises(ValueError, match="robot"):
        PipelineConfig(robot="no_such_robot")

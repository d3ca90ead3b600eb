"""Fuzz the YAML settings: ``load_pipeline_config`` and ``ElevationMapperConfig.from_yaml``."""

import atheris

import common

with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav.mapping.elevation_mapper import ElevationMapperConfig
    from hybridtrav.config.settings import load_pipeline_config


def test_one_input(data: bytes) -> None:
    path = common.scratch_file("config.yaml", data)
    try:
        load_pipeline_config(path, use_environment=False)
    except common.REFUSALS:
        pass
    try:
        ElevationMapperConfig.from_yaml(path).to_core()
    except common.REFUSALS:
        pass


if __name__ == "__main__":
    common.run(test_one_input)

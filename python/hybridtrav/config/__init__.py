"""The configuration: typed settings of every stage, loaded once from the YAML presets beside this file.

The presets (``pipeline/``, ``robots/``, ``sensors/``, ``projection/``, ``mapper.yaml``,
``semantic_costs.yaml``) are package data; ``shipped_config`` is the one way to find them.
"""

from hybridtrav import lazy_exports

_EXPORTS = {
    "hybridtrav.config.settings": "PipelineConfig load_pipeline_config",
    "hybridtrav.config.loading": "SettingsError shipped_config preset_path load_yaml",
}
__getattr__, __dir__, __all__ = lazy_exports(__name__, _EXPORTS)

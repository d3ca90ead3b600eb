"""The configuration: typed settings of every stage, loaded once from the YAML presets beside this file.

The presets (``pipeline/``, ``robots/``, ``sensors/``, ``projection/``, ``mapper.yaml``,
``semantic_costs.yaml``) are package data; ``shipped_config`` is the one way to find them.
"""

from hybridtrav import lazy_exports

_EXPORTS = {
    "PipelineConfig": "hybridtrav.config.settings",
    "load_pipeline_config": "hybridtrav.config.settings",
    "SettingsError": "hybridtrav.config.loading",
    "shipped_config": "hybridtrav.config.loading",
    "preset_path": "hybridtrav.config.loading",
    "load_yaml": "hybridtrav.config.loading",
}
__all__ = list(_EXPORTS)
__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

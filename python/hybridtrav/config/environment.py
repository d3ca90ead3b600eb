"""Environment overrides of the configuration, ``HYBRIDTRAV_<SECTION>__<FIELD>=value``, read by pydantic-settings.

pydantic-settings finds the variables (prefix, case, the ``__`` nesting); each value is then read as
YAML (``0.7``, ``[ros1]``, ``true``), as in the files. A variable with the prefix must either name a
setting or be one of ``OTHER_VARIABLES`` (used by the tests, the fuzzers and the ROS wrapper), so a
misspelt one (``HYBRIDTRAV_FUSION_ALPHA``) is refused instead of silently doing nothing.
"""

from __future__ import annotations

import os
from typing import Any, Iterable, Mapping, Optional

import yaml
from pydantic import create_model
from pydantic_settings import BaseSettings, EnvSettingsSource, SettingsConfigDict

from hybridtrav.config.loading import SettingsError

ENV_PREFIX = "HYBRIDTRAV_"
DELIMITER = "__"
# HYBRIDTRAV_ variables that are not settings: test data, fuzzing scratch, the ROS wrapper's interpreter
OTHER_VARIABLES = frozenset({"HYBRIDTRAV_RELLIS_SAMPLE", "HYBRIDTRAV_FUZZ_SCRATCH", "HYBRIDTRAV_PYTHON"})


def setting_variables(environ: Mapping[str, str], prefix: str = ENV_PREFIX) -> dict[str, str]:
    """The variables of ``environ`` that are settings (with the prefix and a ``__``); empty names refused."""
    found = {}
    for name, value in environ.items():
        if not name.upper().startswith(prefix) or DELIMITER not in name[len(prefix):]:
            continue
        if any(not key for key in name[len(prefix):].split(DELIMITER)):
            raise SettingsError(f"environment override {name} has an empty section or field name")
        found[name] = value
    return found


def _read_with_pydantic_settings(variables: Mapping[str, str], sections: Iterable[str], prefix: str) -> dict:
    """Nested string values of ``variables`` as pydantic-settings reads them into one field per section."""

    class _Source(EnvSettingsSource):
        def _load_env_vars(self) -> Mapping[str, Optional[str]]:
            return {name.lower(): value for name, value in variables.items()}

    fields: dict[str, Any] = {section: (dict[str, Any], {}) for section in sections}
    model = create_model("EnvironmentOverrides", __base__=BaseSettings, **fields)
    model.model_config = SettingsConfigDict(env_prefix=prefix, env_nested_delimiter=DELIMITER, extra="ignore")

    @classmethod
    def sources(cls, settings_cls, init_settings, env_settings, dotenv_settings, file_secret_settings):
        return (_Source(settings_cls),)

    model.settings_customise_sources = sources
    return {k: v for k, v in model().model_dump().items() if v}


def _parse_values(node: Any, name: str) -> Any:
    if isinstance(node, dict):
        return {key: _parse_values(value, name) for key, value in node.items()}
    if not isinstance(node, str):
        return node
    try:
        return yaml.safe_load(node)
    except yaml.YAMLError as error:
        raise SettingsError(f"environment override {name}={node!r} is not a valid value: {error}") from None


def environment_overrides(environ: Optional[Mapping[str, str]] = None, prefix: str = ENV_PREFIX) -> dict[str, Any]:
    """Nested overrides from ``HYBRIDTRAV_FUSION__ALPHA=0.6``-style variables (values parsed as YAML).

    Sections and fields are lower-cased. Variables without a double underscore after the prefix
    (``HYBRIDTRAV_RELLIS_SAMPLE``) are not settings; ``check_variables`` decides whether they are allowed.
    """
    variables = setting_variables(os.environ if environ is None else environ, prefix)
    sections = {name[len(prefix):].split(DELIMITER)[0].lower() for name in variables}
    nested = _read_with_pydantic_settings(variables, sorted(sections), prefix)
    return {section: _parse_values(value, f"{prefix}{section.upper()}") for section, value in nested.items()}


def check_variables(environ: Mapping[str, str], known: Mapping[str, Any], prefix: str = ENV_PREFIX) -> None:
    """Refuse (SettingsError naming it) a prefixed variable that names no setting of ``known``.

    ``known`` is a settings tree as the loaded defaults give it (section -> field -> ...).
    """
    for name in environ:
        if not name.upper().startswith(prefix) or name.upper() in OTHER_VARIABLES:
            continue
        keys = [key.lower() for key in name[len(prefix):].split(DELIMITER)]
        if len(keys) < 2:
            section = next((k for k in sorted(known, key=len, reverse=True) if keys[0].startswith(k + "_")), None)
            if section is not None:  # HYBRIDTRAV_FUSION_ALPHA: one underscore where two are needed
                fixed = f"{prefix}{section.upper()}{DELIMITER}{keys[0][len(section) + 1:].upper()}"
                raise SettingsError(f"environment variable {name} is not a setting; did you mean {fixed} "
                                    f"(two underscores between section and field)?")
            raise SettingsError(f"environment variable {name} is not a setting: settings are "
                                f"{prefix}<SECTION>{DELIMITER}<FIELD> (sections: {sorted(known)}); "
                                f"other variables: {sorted(OTHER_VARIABLES)}")
        node: Any = known
        for depth, key in enumerate(keys):
            if not isinstance(node, Mapping):
                break  # a value that is itself free-form (a sensor preset name, a list)
            if key not in node:
                where = DELIMITER.join(k.upper() for k in keys[:depth]) or "the configuration"
                raise SettingsError(f"environment variable {name}: {where} has no setting {key!r}; "
                                    f"known: {sorted(node)}")
            node = node[key]

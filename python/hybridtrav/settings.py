"""Loading YAML settings files: shipped presets by name, user files by path, environment overrides.

Every configurable part of hybridtrav has a pydantic model; this module turns YAML files (and
``HYBRIDTRAV_<SECTION>__<FIELD>=value`` environment variables) into the plain dictionaries those
models validate, with errors that name the file and the offending key.
"""

from __future__ import annotations

import os
from importlib import resources
from pathlib import Path
from typing import Any, Mapping, Optional

import yaml

ENV_PREFIX = "HYBRIDTRAV_"


class SettingsError(ValueError):
    """A settings file or override that cannot be used; the message names the source and the problem."""


def preset_path(area: str, name: str) -> Path:
    """The shipped preset ``python/hybridtrav/config/<area>/<name>.yaml``; KeyError listing the choices."""
    folder = resources.files("hybridtrav") / "config" / area
    candidate = folder / f"{name}.yaml"
    if not candidate.is_file():
        known = sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml")) if folder.is_dir() else []
        raise KeyError(f"no shipped {area} preset {name!r}; choose one of {known}")
    return Path(str(candidate))


def load_yaml(path: Path | str) -> dict[str, Any]:
    """Read a YAML mapping; SettingsError naming the file when it is missing, malformed or not a mapping."""
    path = Path(path)
    try:
        text = path.read_text()
    except FileNotFoundError:
        raise SettingsError(f"settings file not found: {path}") from None
    except (OSError, UnicodeDecodeError) as error:
        raise SettingsError(f"cannot read settings file {path}: {error}") from None
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as error:
        raise SettingsError(f"settings file {path} is not valid YAML: {error}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise SettingsError(f"settings file {path} must hold a mapping at the top, got {type(data).__name__}")
    return data


def merge(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """Recursive merge: mappings merge key by key, anything else in ``override`` replaces ``base``."""
    merged = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(merged.get(key), Mapping):
            merged[key] = merge(merged[key], value)
        else:
            merged[key] = value
    return merged


def environment_overrides(environ: Optional[Mapping[str, str]] = None, prefix: str = ENV_PREFIX) -> dict[str, Any]:
    """Nested overrides from ``HYBRIDTRAV_FUSION__ALPHA=0.6``-style variables (values parsed as YAML).

    Sections and fields are separated by a double underscore and lower-cased. Variables that do not
    contain a double underscore after the prefix (``HYBRIDTRAV_RELLIS_SAMPLE``) are not settings.
    """
    environ = os.environ if environ is None else environ
    overrides: dict[str, Any] = {}
    for name, raw in environ.items():
        if not name.startswith(prefix) or "__" not in name[len(prefix):]:
            continue
        keys = [k.lower() for k in name[len(prefix):].split("__")]
        if any(not k for k in keys):
            raise SettingsError(f"environment override {name} has an empty section or field name")
        try:
            value = yaml.safe_load(raw)
        except yaml.YAMLError as error:
            raise SettingsError(f"environment override {name}={raw!r} is not a valid value: {error}") from None
        node = overrides
        for key in keys[:-1]:
            node = node.setdefault(key, {})
            if not isinstance(node, dict):
                raise SettingsError(f"environment override {name} conflicts with another override")
        node[keys[-1]] = value
    return overrides

"""Loading YAML settings files: the shipped presets beside this module, user files by path, merging.

Every configurable part of hybridtrav has a pydantic model; this module turns YAML files into the
plain dictionaries those models validate, with errors that name the file and the offending key.
``shipped_config`` is the one place that knows where the shipped presets live.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

import yaml

CONFIG_DIR = Path(__file__).resolve().parent


class SettingsError(ValueError):
    """A settings file or override that cannot be used; the message names the source and the problem."""


def shipped_config(*parts: str) -> Path:
    """The path of a shipped configuration file or folder, ``python/hybridtrav/config/<parts...>``."""
    return CONFIG_DIR.joinpath(*parts)


def preset_path(area: str, name: str) -> Path:
    """The shipped preset ``python/hybridtrav/config/<area>/<name>.yaml``; KeyError listing the choices."""
    folder = shipped_config(area)
    candidate = folder / f"{name}.yaml"
    if not candidate.is_file():
        known = sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []
        raise KeyError(f"no shipped {area} preset {name!r}; choose one of {known}")
    return candidate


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


def describe_validation_error(error: Any) -> str:
    """A pydantic ValidationError as one line per problem, ``section.field: what is wrong (got value)``,
    without pydantic's type codes and links."""
    problems = []
    for item in error.errors():
        where = ".".join(str(part) for part in item["loc"])
        if item["type"] == "extra_forbidden":
            problems.append(f"{where}: not a setting (`hybridtrav dump-config` prints every setting)")
            continue
        message = item["msg"].removeprefix("Value error, ")
        got = item.get("input")
        shown = "" if isinstance(got, (dict, list)) or got is None else f" (got {got!r})"
        problems.append(f"{where + ': ' if where else ''}{message[0].lower() + message[1:]}{shown}")
    return "; ".join(problems)

"""Reading what the user typed: positions, flag values checked against the typed settings, input files.

Every refusal is a ``UsageError`` whose message names the flag or file and says what is expected, so
the commands print one line and exit with status 2.
"""

from __future__ import annotations

import re
import zipfile
from pathlib import Path
from typing import Any

from pydantic import BaseModel, TypeAdapter, ValidationError


class UsageError(ValueError):
    """Bad input on the command line; the message names the flag or file and the fix."""


_SEPARATOR = re.compile(r"\s*,\s*|\s+")


def parse_point(flag: str, text: str) -> tuple[float, float]:
    """'x,y', 'x, y' or 'x y' in metres (negative numbers too) -> (x, y)."""
    parts = [p for p in _SEPARATOR.split(text.strip()) if p]
    try:
        x, y = (float(p) for p in parts)
    except ValueError:
        raise UsageError(f"{flag} {text!r}: expected a position 'x,y' in metres, e.g. {flag}=-14,2.7") from None
    if not all(abs(v) < float("inf") for v in (x, y)):
        raise UsageError(f"{flag} {text!r}: the position must be finite")
    return x, y


def checked_setting(flag: str, model: type[BaseModel], field: str, value: Any) -> Any:
    """``value`` validated as ``model.field`` (the setting the flag overrides); UsageError naming the flag."""
    try:
        return TypeAdapter(model.model_fields[field].annotation).validate_python(value)
    except ValidationError as error:
        reason = error.errors()[0]["msg"]
        raise UsageError(f"{flag} {value!r}: {reason[0].lower() + reason[1:]}") from None


def at_least_one(flag: str, value: int | None) -> int | None:
    if value is not None and value < 1:
        raise UsageError(f"{flag} {value}: must be at least 1 (leave {flag} out to process every frame)")
    return value


def existing_file(flag: str, path: Path | None) -> Path | None:
    if path is not None and not path.is_file():
        raise UsageError(f"{flag} {path}: no such file")
    return path


def load_layers(path: Path):
    """The grid of a layers.npz written by `run`/`demo`; UsageError naming the file when it is not one."""
    from hybridtrav.io.npz import load_grid_npz

    hint = "give the layers.npz that `hybridtrav run` or `demo` wrote"
    if not path.is_file():
        raise UsageError(f"{path}: no such file ({hint})")
    if not zipfile.is_zipfile(path):
        raise UsageError(f"{path} is not a layers archive (.npz); {hint}")
    try:
        return load_grid_npz(path).grid
    except ValueError as error:
        raise UsageError(f"{error} ({hint})") from None


def message_of(error: BaseException) -> str:
    """The text of an exception as one line for the user (KeyError's str() adds quotes)."""
    text = error.args[0] if isinstance(error, KeyError) and error.args else str(error)
    return str(text)

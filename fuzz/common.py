"""Shared pieces of the atheris harnesses: the exceptions that count as a clean refusal, and files.

A harness calls the entry point with input built from the fuzz bytes; a refusal with one of
``REFUSALS`` (the documented error types of docs/reliability.md) is the expected outcome for bad
input, anything else (another exception, a crash, a hang) is a finding.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

REFUSALS: tuple[type[BaseException], ...] = (ValueError, TypeError, KeyError, FileNotFoundError)

# run_all.py hands each harness a folder it removes afterwards (libFuzzer ends with _exit, so atexit
# clean-up does not run after a fuzzing session; it does when a harness is run by hand).
if os.environ.get("HYBRIDTRAV_FUZZ_SCRATCH"):
    _SCRATCH = Path(os.environ["HYBRIDTRAV_FUZZ_SCRATCH"])
    _SCRATCH.mkdir(parents=True, exist_ok=True)
else:
    _SCRATCH = Path(tempfile.mkdtemp(prefix="hybridtrav-fuzz-"))
    atexit.register(shutil.rmtree, _SCRATCH, ignore_errors=True)


def scratch_file(name: str, data: bytes) -> Path:
    """Write ``data`` to ``name`` in this process's scratch folder (reused between inputs)."""
    path = _SCRATCH / name
    path.write_bytes(data)
    return path


def scratch_dir() -> Path:
    """The scratch folder itself (for entry points that read a folder)."""
    return _SCRATCH


def run(test_one_input) -> None:
    """Hand ``test_one_input`` to atheris with this process's command line (libFuzzer flags)."""
    import atheris

    atheris.Setup(sys.argv, test_one_input)
    atheris.Fuzz()


def quiet() -> None:
    """Silence OpenCV's warnings on unreadable images (they are expected here)."""
    os.environ.setdefault("OPENCV_LOG_LEVEL", "ERROR")

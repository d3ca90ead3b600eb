"""Fuzzing figures: every atheris harness of fuzz/ for 120 s (10 s with --quick); executions, crashes.

The same run as ``python fuzz/run_all.py --seconds 120 --results benchmarks/results/fuzzing.json``
(that command is the documented longer run; ``make fuzz`` is the bounded one of about a minute).
A crash makes a row say so; the findings fixed so far are listed in the last row.
"""

from __future__ import annotations

import importlib.util
import tempfile
from pathlib import Path

RUNNER = Path(__file__).resolve().parents[1] / "fuzz" / "run_all.py"


def _runner():
    spec = importlib.util.spec_from_file_location("fuzz_run_all", RUNNER)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module


def run(ctx) -> list[dict]:
    runner = _runner()
    seconds = 10 if ctx.quick else 120
    artifacts = Path(tempfile.gettempdir()) / "hybridtrav-fuzz"
    results = [runner.run_harness(name, seconds, artifacts) for name in runner.harnesses()]
    return runner.results_record(results, seconds)["rows"]

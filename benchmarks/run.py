"""Benchmark harness: runs every benchmark, prints a table, writes benchmarks/RESULTS.md.

Two kinds of benchmark are collected:
- C++ executables built from benchmarks/cpp/*.cpp (found as <build-dir>/benchmarks/bench_*); each
  prints one JSON object per line, a row of figures;
- Python modules benchmarks/bench_*.py, each with ``run(ctx) -> list[dict]``.

A row is ``{"figure": str, "value": float, "unit": str, "target": str (optional), "note": str
(optional)}``. Each benchmark's rows are kept in benchmarks/results/<name>.json with the machine they
were measured on, so one benchmark can be re-run (``--only NAME``) without losing the others'
figures, and RESULTS.md is always rebuilt from all of them.
"""

from __future__ import annotations

import argparse
import datetime as dt
import importlib.util
import json
import os
import platform
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

HERE = Path(__file__).resolve().parent


@dataclass
class Context:
    """What a Python benchmark gets: where the build is, and whether to run a short version."""

    build_dir: Path
    quick: bool


# The instruction-set flags that decide which fast paths a benchmark could take (vector width, FMA,
# bfloat16/AMX for the segmentation network); named in every section so rows from different CPUs
# are never compared unknowingly.
RELEVANT_CPU_FLAGS = ("sse4_2", "avx", "avx2", "fma", "avx512f", "avx512_vnni", "avx512_bf16", "amx_bf16", "amx_int8")


def machine_description() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        cpuinfo = Path("/proc/cpuinfo").read_text().splitlines()
    except OSError:
        cpuinfo = []
    models = [line.split(":", 1)[1].strip() for line in cpuinfo if line.startswith("model name")]
    flag_lines = [line.split(":", 1)[1].split() for line in cpuinfo if line.startswith("flags")]
    cpu = models[0] if models else cpu
    flags = set(flag_lines[0]) if flag_lines else set()
    shown = " ".join(f for f in RELEVANT_CPU_FLAGS if f in flags) or "flags unknown"
    cpu = f"{cpu} [{shown}]"
    os_name = platform.platform()
    try:
        for line in Path("/etc/os-release").read_text().splitlines():
            if line.startswith("PRETTY_NAME="):
                os_name = line.split("=", 1)[1].strip('"')
    except OSError:
        pass
    return f"{cpu}, {os.cpu_count()} cores, {os_name}, Python {platform.python_version()}"


def run_cpp(executable: Path) -> list[dict]:
    out = subprocess.run([str(executable)], check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.startswith("{")]


def run_python(path: Path, ctx: Context) -> list[dict]:
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    assert spec.loader is not None
    spec.loader.exec_module(module)
    return module.run(ctx)


def discover(build_dir: Path) -> dict[str, object]:
    found: dict[str, object] = {}
    for exe in sorted((build_dir / "benchmarks").glob("bench_*")):
        if exe.is_file() and os.access(exe, os.X_OK):
            found[exe.name.removeprefix("bench_")] = exe
    for py in sorted(HERE.glob("bench_*.py")):
        found[py.stem.removeprefix("bench_")] = py
    return found


def write_results_md(path: Path) -> None:
    lines = [
        "# Benchmark results",
        "",
        "Written by `make bench` (benchmarks/run.py) from benchmarks/results/*.json; do not edit by hand.",
        "Each section names the machine and date of its run. Lower bounds, where given, were measured",
        "in the same run on the same machine.",
        "",
    ]
    for result_file in sorted((HERE / "results").glob("*.json")):
        record = json.loads(result_file.read_text())
        if not {"name", "date", "machine", "rows"} <= set(record):
            continue  # a benchmark's own data file (e.g. risk_calibration.json), not a table of rows
        lines += [f"## {record['name']}", "", f"{record['date']} on {record['machine']}", ""]
        lines += ["| figure | value | unit | target | note |", "|---|---:|---|---|---|"]
        for row in record["rows"]:
            value = row["value"]
            shown = f"{value:.4g}" if isinstance(value, float) else str(value)
            lines.append(
                f"| {row['figure']} | {shown} | {row.get('unit', '')} | {row.get('target', '')} "
                f"| {row.get('note', '')} |"
            )
        lines.append("")
    path.write_text("\n".join(lines))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build-dir", type=Path, default=Path("build/dev"))
    parser.add_argument("--results", type=Path, default=HERE / "RESULTS.md")
    parser.add_argument("--only", action="append", help="run only these benchmarks (repeatable)")
    parser.add_argument("--quick", action="store_true", help="short runs, for checking the harness")
    args = parser.parse_args()

    ctx = Context(build_dir=args.build_dir.resolve(), quick=args.quick)
    benchmarks = discover(ctx.build_dir)
    if args.only:
        unknown = sorted(set(args.only) - set(benchmarks))
        if unknown:
            print(f"[ERROR] unknown benchmarks {unknown}; known: {sorted(benchmarks)}", file=sys.stderr)
            return 2
        benchmarks = {k: v for k, v in benchmarks.items() if k in args.only}
    machine = machine_description()
    (HERE / "results").mkdir(exist_ok=True)
    for name, target in benchmarks.items():
        print(f"== {name}", flush=True)
        rows = run_cpp(target) if isinstance(target, Path) and target.suffix != ".py" else None
        if rows is None:
            rows = run_python(target, ctx)
        for row in rows:
            print(f"  {row['figure']:<60} {row['value']:>12.4g} {row.get('unit', '')}")
        record = {
            "name": name,
            "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "machine": machine,
            "rows": rows,
        }
        (HERE / "results" / f"{name}.json").write_text(json.dumps(record, indent=1) + "\n")
    write_results_md(args.results)
    print(f"wrote {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Run every atheris harness (fuzz/fuzz_*.py) for a bounded time; exit non-zero if any crashed.

Each harness runs in its own subprocess with ``-max_total_time=SECONDS``, starting from its seed
corpus ``fuzz/corpus/<harness>/`` (read only: new inputs go to a temporary folder), and libFuzzer's
final statistics give the executions. A crash (an exception other than the documented refusals, a
failed assertion, a signal, a timeout of one input) leaves its input under ``--artifacts``.
``--results FILE`` writes the figures as a benchmark results record (benchmarks/run.py's format).

    python fuzz/run_all.py --seconds 8          # make fuzz: about a minute in all
    python fuzz/run_all.py --seconds 120 --results benchmarks/results/fuzzing.json
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import os
import re
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
# Findings of these harnesses, fixed in the owning module (also recorded in docs/reliability.md).
FOUND_AND_FIXED = [
    "fuzz_config: ElevationMapperConfig.from_yaml let yaml.YAMLError escape on invalid YAML (now ValueError)",
    "fuzz_ros_messages: a PointCloud2 x/y/z field with count > 1 gave an IndexError (or a mis-shaped cloud; now ValueError)",
    "fuzz_npz: an archive member that is not a .npy file came back as bytes and gave an AttributeError (now ValueError)",
]
EXECUTIONS = re.compile(r"stat::number_of_executed_units:\s*(\d+)")


def harnesses() -> list[str]:
    """Names of the harnesses: fuzz/fuzz_<name>.py."""
    return sorted(p.stem.removeprefix("fuzz_") for p in HERE.glob("fuzz_*.py"))


def run_harness(name: str, seconds: int, artifacts: Path, seed: int | None = None) -> dict:
    """Fuzz one harness for ``seconds``; returns its executions, crash flag and the output tail."""
    artifacts.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=f"fuzz-{name}-") as work:
        corpus = HERE / "corpus" / name
        command = [
            sys.executable, str(HERE / f"fuzz_{name}.py"), work, *([str(corpus)] if corpus.is_dir() else []),
            f"-max_total_time={seconds}", "-print_final_stats=1", "-timeout=20", "-rss_limit_mb=4096",
            f"-artifact_prefix={artifacts}/{name}-", *([f"-seed={seed}"] if seed is not None else []),
        ]
        env = dict(os.environ, HYBRIDTRAV_FUZZ_SCRATCH=str(Path(work) / "scratch"))
        process = subprocess.run(command, capture_output=True, text=True, timeout=seconds + 120, env=env)
    output = process.stdout + process.stderr
    found = EXECUTIONS.findall(output)
    return {
        "harness": name,
        "executions": int(found[-1]) if found else 0,
        "crashed": process.returncode != 0,
        "tail": "\n".join(output.splitlines()[-25:]),
    }


def results_record(results: list[dict], seconds: int) -> dict:
    """The figures as a benchmarks/run.py results record."""
    sys.path.insert(0, str(HERE.parent / "benchmarks"))
    from run import machine_description

    rows = [
        {"figure": f"fuzz_{r['harness']}: executions in {seconds} s", "value": r["executions"],
         "unit": "runs", "target": "no crash", "note": "crashed" if r["crashed"] else "no crash"}
        for r in results
    ]
    rows.append({"figure": "harnesses that crashed", "value": sum(r["crashed"] for r in results),
                 "unit": "harnesses", "target": "0", "note": f"{len(results)} harnesses, atheris"})
    rows.append({"figure": "crashes found and fixed", "value": len(FOUND_AND_FIXED), "unit": "findings",
                 "target": "", "note": "; ".join(FOUND_AND_FIXED)})
    return {
        "name": "fuzzing",
        "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
        "machine": machine_description(),
        "rows": rows,
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=int, default=8, help="fuzzing time per harness")
    parser.add_argument("--only", action="append", help="run only these harnesses (repeatable)")
    parser.add_argument("--artifacts", type=Path, default=Path(tempfile.gettempdir()) / "hybridtrav-fuzz")
    parser.add_argument("--results", type=Path, help="write the figures as a results JSON here")
    parser.add_argument("--seed", type=int, help="libFuzzer seed (CI passes one, so a run is repeatable)")
    args = parser.parse_args()
    names = args.only or harnesses()
    unknown = sorted(set(names) - set(harnesses()))
    if unknown:
        print(f"unknown harnesses {unknown}; known: {harnesses()}", file=sys.stderr)
        return 2
    results = []
    for name in names:
        result = run_harness(name, args.seconds, args.artifacts, args.seed)
        results.append(result)
        status = "CRASH" if result["crashed"] else "ok"
        print(f"fuzz_{name:<14} {result['executions']:>10} executions  {status}", flush=True)
        if result["crashed"]:
            print(result["tail"], file=sys.stderr)
    if args.results:
        args.results.write_text(json.dumps(results_record(results, args.seconds), indent=1) + "\n")
    crashed = [r["harness"] for r in results if r["crashed"]]
    if crashed:
        print(f"crashes in {crashed}; inputs under {args.artifacts}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

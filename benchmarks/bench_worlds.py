"""Multi-world evaluation as a benchmark: the pipeline on 28 simulated worlds, three segmenters.

Figures (``hybridtrav.evaluation.worlds``; definitions in docs/lethal.md and the module docstring):
per segmenter, the mean and worst true-obstacle recall and false lethal share on the cells seen by
LIDAR and camera and on the cells seen by the LIDAR, plan success, path points on true lethal cells
and the planned path's cost over the true-map optimum; and the wall time of the whole evaluation
(simulation of uncached worlds included), run at ``nice -n 10`` on the shared 2-core machine.

The worlds are the seeds of record (``evaluation/worlds.py``): 4 investigation worlds, 6 held out
until 2026-12-16, 6 held out until 2026-12-17, 6 held out in session 4 (scored once in its final
run, looked at since) and 6 fresh held-out ones (simulated at the start of session 6, scored once in
its final run), aggregated per group. The same evaluation is the command ``hybridtrav evaluate-worlds``.
``--quick`` (and ``make bench`` with quick set): 2 worlds x 10 frames, oracle and geometry only.
The full run writes the per-world tables to ``benchmarks/results/worlds.md`` and the plot to
``docs/images/worlds_recall_false_lethal.png``. Run alone with
``nice -n 10 python benchmarks/bench_worlds.py [--quick] [--seeds 11,23] [--out DIR]``.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
PLOT = HERE.parent / "docs" / "images" / "worlds_recall_false_lethal.png"


def evaluate(quick: bool, seeds=None, out_dir: Path | None = None, segmenters=None, erfnet_seeds=None):
    from hybridtrav.evaluation.worlds import HELDOUT_SEEDS, INVESTIGATION_SEEDS, QUICK_SEEDS, evaluate_worlds

    if seeds is None:
        seeds = QUICK_SEEDS if quick else INVESTIGATION_SEEDS + HELDOUT_SEEDS
    if segmenters is None:
        segmenters = ("oracle", "none") if quick else ("oracle", "torchscript", "none")
    out_dir = out_dir or Path("/tmp/hybridtrav_worlds") / ("quick" if quick else "full")
    frames = 10 if quick else 60
    return evaluate_worlds(seeds, segmenters, frames=frames, out_dir=out_dir, progress=print,
                           segmenter_seeds={"torchscript": erfnet_seeds} if erfnet_seeds is not None else None)


def cached_erfnet_seeds(seeds, frames: int) -> list[int]:
    """The seeds whose drive has every ERFNet mask cached (``--erfnet-cached``)."""
    from hybridtrav.evaluation.worlds import DEFAULT_CACHE, cached_masks

    return [s for s in seeds if cached_masks(DEFAULT_CACHE / f"seed{s:03d}_f{frames}") >= frames]


def rows_of(results, time_note: str = "") -> list[dict]:
    rows = [{"figure": f"evaluation of {len(results.seeds)} worlds x {results.frames} frames, "
                       f"{len(results.segmenters)} segmenters, wall time", "value": round(results.seconds, 1),
             "unit": "s", "note": time_note or "nice -n 10, shared 2-core machine; simulation of uncached worlds "
                                               "and ERFNet masks (cached per image after the first run) included"}]
    for name in results.segmenters:
        a = results.aggregate(name)
        for cells, label in (("lidar_camera", "LIDAR+camera cells"), ("lidar", "LIDAR cells")):
            c = a[cells]
            for key, unit_label, target in (("recall_mean", "recall mean", ">= 97 % (oracle)"),
                                            ("recall_worst", "recall worst world", ">= 90 % (oracle)"),
                                            ("false_lethal_mean", "false lethal mean", ""),
                                            ("false_lethal_worst", "false lethal worst world", "<= 5 % (oracle)")):
                value = c[key]
                rows.append({"figure": f"{name}: {unit_label}, {label}",
                             "value": math.nan if value is None else round(100 * value, 2), "unit": "%",
                             "target": target if cells == "lidar_camera" else ""})
        p = a["plan"]
        rows.append({"figure": f"{name}: plan success (worlds whose true map has a path)",
                     "value": p["success"], "unit": f"of {p['worlds_with_true_path']}", "target": ">= 95 % (oracle)"})
        rows.append({"figure": f"{name}: planned points on true lethal cells", "value": p["points_on_true_lethal"],
                     "unit": "points", "target": "0"})
        rows.append({"figure": f"{name}: planned path cost / true-map optimum, mean",
                     "value": math.nan if p["cost_ratio_mean"] is None else round(p["cost_ratio_mean"], 3),
                     "unit": "x", "target": "<= 1.10 (oracle)"})
        rows.append({"figure": f"{name}: planned path cost / optimum on the cells the map knows, mean",
                     "value": math.nan if p["cost_ratio_known_mean"] is None else round(p["cost_ratio_known_mean"], 3),
                     "unit": "x", "note": "diagnostic: the issue's optimum may cross ground the LIDAR never saw"})
        for group in results.groups:  # per seed group: the L+C figures the targets are on, and plans
            g = results.aggregate(name, group=group)
            c, gp = g["lidar_camera"], g["plan"]
            for key, label in (("recall_mean", "recall mean"), ("recall_worst", "recall worst world"),
                               ("false_lethal_worst", "false lethal worst world")):
                rows.append({"figure": f"{name}, {group} ({g['worlds']} worlds): {label}, LIDAR+camera cells",
                             "value": math.nan if c[key] is None else round(100 * c[key], 2), "unit": "%"})
            rows.append({"figure": f"{name}, {group}: plan success", "value": gp["success"],
                         "unit": f"of {gp['worlds_with_true_path']}"})
    return rows


def run(ctx) -> list[dict]:
    results = evaluate(ctx.quick)
    if not ctx.quick:
        (HERE / "results" / "worlds.md").write_text(results.report_markdown())
        results.plot(PLOT)
    return rows_of(results)


def record(rows: list[dict]) -> None:
    """Write benchmarks/results/worlds.json as run.py does and rebuild RESULTS.md from all results."""
    import datetime as dt
    import importlib.util
    import json

    spec = importlib.util.spec_from_file_location("bench_run", HERE / "run.py")
    harness = importlib.util.module_from_spec(spec)
    sys.modules["bench_run"] = harness  # its dataclass looks its module up
    spec.loader.exec_module(harness)
    entry = {"name": "worlds", "date": dt.datetime.now(dt.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
             "machine": harness.machine_description(), "rows": rows}
    (HERE / "results" / "worlds.json").write_text(json.dumps(entry, indent=1) + "\n")
    harness.write_results_md(HERE / "RESULTS.md")


def write_docs(results, time_note: str = "") -> None:
    """benchmarks/results/worlds.md (tables), the plot in docs/images/, worlds.json and RESULTS.md."""
    (HERE / "results" / "worlds.md").write_text(results.report_markdown())
    results.plot(PLOT)
    record(rows_of(results, time_note))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="2 worlds x 10 frames, oracle and geometry only")
    parser.add_argument("--seeds", help="comma-separated world seeds (never 0)")
    parser.add_argument("--segmenters", help="comma-separated: oracle, torchscript, none")
    parser.add_argument("--out", type=Path, help="output folder (worlds.json, worlds.md, worlds.png)")
    parser.add_argument("--erfnet-cached", action="store_true",
                        help="run ERFNet only on the worlds whose masks are all cached (it costs seconds per frame)")
    parser.add_argument("--merge-into", type=Path,
                        help="a worlds.json of an earlier run: its rows are kept, this run's are added or replace them")
    parser.add_argument("--write-docs", action="store_true",
                        help="also write benchmarks/results/worlds.md and the plot in docs/images/")
    parser.add_argument("--render", type=Path, help="evaluate nothing: write the docs from this worlds.json")
    parser.add_argument("--time-note", default="", help="note for the wall-time figure (e.g. for merged runs)")
    args = parser.parse_args()
    if args.render:
        from hybridtrav.evaluation.worlds_report import WorldsResults

        write_docs(WorldsResults.from_json(args.render), args.time_note)
        return
    seeds = [int(s) for s in args.seeds.split(",")] if args.seeds else None
    segmenters = args.segmenters.split(",") if args.segmenters else None
    start = time.perf_counter()
    erfnet = None
    if args.erfnet_cached:
        from hybridtrav.evaluation.worlds import HELDOUT_SEEDS, INVESTIGATION_SEEDS

        erfnet = cached_erfnet_seeds(seeds or INVESTIGATION_SEEDS + HELDOUT_SEEDS, 10 if args.quick else 60)
        print(f"ERFNet on the worlds with cached masks: {erfnet}")
    results = evaluate(args.quick, seeds, args.out, segmenters, erfnet)
    if args.merge_into:
        from hybridtrav.evaluation.worlds_report import WorldsResults

        results = WorldsResults.from_json(args.merge_into).merged(results)
        results.write(args.merge_into.parent / "merged")
    if args.write_docs:
        write_docs(results, args.time_note)
    print(results.report_markdown())
    print(f"total {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()

"""Long recording: a 10 Hz drive of many frames through `run`'s default outputs; speed, memory, size.

The sequence is made cheaply: the simulator renders a short drive once (``BASE_FRAMES`` frames of
world seed 3, the default 640x400 camera and Ouster scan), held in memory, and it is looped with the
pose advancing: loop k replays the same clouds and images with every pose shifted by k times the
base drive's displacement (plus one step), and stamps continuing at 10 Hz, so the map keeps moving
over new ground like a real drive (the world repeats, which costs the pipeline the same). Each mode runs
``runner.run_frames`` with the default `run` settings and outputs (the next frame segmented ahead in a
thread, pictures off, drive.mp4 drawn with array operations by the background render worker, which drops
what it cannot draw, compressed bags every 100th frame, the video every 5th, the whole-drive map) and
the end-of-run files. Figures per mode: frames/s and the extrapolated time for 6,000 frames; resident memory
of the run's process (VmRSS, sampled) after 10 % of the frames, at the end, the growth in between and
the peak; the output folder's size and its extrapolation to 6,000 frames (bags per map written, video
and whole-drive files per frame, the end-of-run files of the last window once); the whole-drive map's
tiles and RAM; the CPU time per frame of the run's process. The render
worker is a separate process (not in the RSS figures). Modes: geometry-only (segmenter none) and hybrid
(the shipped ERFNet on the CPU). ``HYBRIDTRAV_BENCH_FRAMES`` sets the frames per mode (default 600 /
300; --quick: 60); ``HYBRIDTRAV_BENCH_HYBRID_FRAMES`` the hybrid mode's alone.
"""

from __future__ import annotations

import dataclasses
import os
import resource
import shutil
import tempfile
import time
from pathlib import Path

import numpy as np

BASE_FRAMES = 40
TARGET_FRAMES = 6000


def rss_mib() -> float:
    for line in Path("/proc/self/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def cpu_flags() -> str:
    from hybridtrav.segmentation.cpu_inference import cpu_flags as flags_of_this_cpu

    have = flags_of_this_cpu()
    return ", ".join(f for f in ("avx2", "fma", "avx512f") if f in have) if have else "?"


class LoopedDrive:
    """``total`` frames from ``base`` looped with the pose advancing (see the module docstring)."""

    def __init__(self, base: list, total: int, rate_hz: float = 10.0):
        self.base, self.total, self.dt = base, total, 1.0 / rate_hz
        first, last, before = (f.T_map_lidar[:3, 3] for f in (base[0], base[-1], base[-2]))
        self.shift = np.zeros(3)
        self.shift[:2] = (last - first + (last - before))[:2]

    def __len__(self) -> int:
        return self.total

    def __iter__(self):
        stamp0 = self.base[0].stamp
        for i in range(self.total):
            loop, frame = divmod(i, len(self.base))
            T = self.base[frame].T_map_lidar.copy()
            T[:3, 3] += loop * self.shift
            yield dataclasses.replace(self.base[frame], T_map_lidar=T, stamp=stamp0 + i * self.dt, index=i)


def folder_mib(folder: Path) -> float:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file()) / (1 << 20)


def output_sizes(out: Path) -> dict[str, float]:
    """MiB of what grows with the drive (bags, video, whole-drive tiles) and of the fixed end-of-run files."""
    grows = {"bags": ["cost_map.bag", "cost_map_ros2"], "video": ["drive.mp4"], "tiles": ["global_map"]}
    sizes = {k: sum(folder_mib(out / n) if (out / n).is_dir() else (out / n).stat().st_size / (1 << 20)
                    for n in names if (out / n).exists()) for k, names in grows.items()}
    sizes["fixed"] = folder_mib(out) - sum(sizes.values())
    return sizes


def extrapolated_mib(r: dict, frames: int = TARGET_FRAMES, bag_every: int = 100) -> float:
    """Bags per map written, video per frame, tiles per frame (distance), plus the fixed files
    (whole_drive.npz/.yaml, which grow with the area, are counted with the tiles' growth rate)."""
    s, n = r["sizes"], r["frames"]
    maps = len(range(0, frames, bag_every)) + 1
    whole_npz = s["fixed"] - 3.5  # layers.npz, cost_map.png/.pgm/.yaml: about 3.5 MiB whatever the length
    return s["bags"] / r["bag_maps"] * maps + (s["video"] + s["tiles"] + max(whole_npz, 0.0)) * frames / n + 3.5


def run_mode(base: list, frames: int, segmenter: str, work: Path) -> dict:
    from hybridtrav.config.settings import load_pipeline_config
    from hybridtrav.pipeline.outputs import RunOutputs
    from hybridtrav.pipeline.pipeline import Pipeline
    from hybridtrav.pipeline.runner import run_frames

    config = load_pipeline_config(None, {"segmentation": {"kind": segmenter}}, use_environment=False)
    pipeline = Pipeline(config)
    out = work / segmenter
    samples: dict[int, float] = {}
    tiles_mib: dict[int, float] = {}  # RAM of the whole-drive map's tiles (bounded by global_map.max_ram_mib)
    mark = max(1, frames // 10)

    def sample(count, _result):
        if count % 10 == 0 or count == mark:
            samples[count] = rss_mib()
            tiles_mib[count] = pipeline.global_map.stats["ram_bytes"] / (1 << 20)

    start, cpu_start = time.perf_counter(), time.process_time()
    with RunOutputs(out, config.outputs, global_map=pipeline.global_map) as outputs:
        summary = run_frames(LoopedDrive(base, frames), pipeline, outputs, on_frame=sample)
        loop_time, cpu_time = time.perf_counter() - start, time.process_time() - cpu_start
        outputs.finish()
    total_time = time.perf_counter() - start
    stats = pipeline.global_map.stats
    early, late = samples.get(mark, float("nan")), samples[max(samples)]
    tiles_growth = tiles_mib[max(tiles_mib)] - tiles_mib.get(mark, float("nan"))
    return {"frames": summary.frames, "loop_s": loop_time, "cpu_s": cpu_time, "sizes": output_sizes(out),
            "bag_maps": len(range(0, summary.frames, config.outputs.bag_every))
            + (1 if (summary.frames - 1) % config.outputs.bag_every else 0), "total_s": total_time, "rss_early": early,
            "rss_end": late, "rss_peak": max(samples.values()), "tiles_growth": tiles_growth,
            "segmenter": f"segmentation.ahead {config.segmentation.ahead}, "
            f"{getattr(pipeline.segmenter, 'precision', '-')} x {getattr(pipeline.segmenter, 'num_threads', '-')} threads", "out_mib": folder_mib(out),
            "tiles": stats["tiles"], "map_ram_mib": stats["ram_bytes"] / (1 << 20), "dropped":
            outputs.render_report.get("dropped", 0), "video_pictures": outputs.render_report.get("video_pictures", 0),
            "stage_ms": {k: round(1000 * v, 1) for k, v in summary.stage_times.items()}}


def run(ctx) -> list[dict]:
    from hybridtrav.datasets.sources import open_source
    from hybridtrav.sim import SimConfig, simulate_sequence

    default = "60" if ctx.quick else None
    work = Path(tempfile.mkdtemp(prefix="hybridtrav-long-"))
    try:
        simulate_sequence(work / "base", SimConfig(seed=3, frames=BASE_FRAMES))
        base = list(open_source(work / "base"))
        rows = []
        for segmenter, label, fallback in (("none", "geometry-only", 600), ("torchscript", "hybrid (ERFNet, CPU)", 300)):
            own = os.environ.get("HYBRIDTRAV_BENCH_HYBRID_FRAMES") if segmenter != "none" else None
            frames = int(own or os.environ.get("HYBRIDTRAV_BENCH_FRAMES") or default or fallback)
            r = run_mode(base, frames, segmenter, work)
            fps = r["frames"] / r["loop_s"]
            note = (f"{r['frames']} frames measured ({BASE_FRAMES}-frame simulated drive looped, pose advancing), "
                    f"CPU flags {cpu_flags()}, _core Release build; {os.cpu_count()} cores; {r['segmenter']}")
            rows += [
                {"figure": f"{label}: frames/s", "value": round(fps, 2), "unit": "frames/s",
                 "target": ">= 8 (hybrid, 2 cores)" if segmenter != "none" else "", "note": note},
                {"figure": f"{label}: CPU time of the run's process per frame", "value": round(1000 * r["cpu_s"] / r["frames"]),
                 "unit": "ms", "note": "all threads of the pipeline's process (not the render worker); on a shared "
                 "machine a steadier figure than wall time"},
                {"figure": f"{label}: 6,000 frames" + ("" if r["frames"] == TARGET_FRAMES else " (extrapolated)"),
                 "value": round(TARGET_FRAMES / fps / 60, 1),
                 "unit": "min", "target": "<= 5 (geometry-only)" if segmenter == "none" else "",
                 "note": f"mean per frame: {r['stage_ms']}"},
                {"figure": f"{label}: RSS after 10 % / end / peak", "value": round(r["rss_end"], 1), "unit": "MiB",
                 "target": "flat", "note": f"after 10 %: {r['rss_early']:.1f}, peak {r['rss_peak']:.1f} "
                 f"(includes the {BASE_FRAMES} base frames held in memory)"},
                {"figure": f"{label}: RSS growth 10 % -> end", "value": round(r["rss_end"] - r["rss_early"], 1),
                 "unit": "MiB", "note": f"of which the whole-drive map's tiles in RAM {r['tiles_growth']:.1f} MiB "
                 "(by design: they grow with the area driven, up to global_map.max_ram_mib, then spill to disk)"},
                {"figure": f"{label}: RSS growth 10 % -> end, without the whole-drive tiles",
                 "value": round(r["rss_end"] - r["rss_early"] - r["tiles_growth"], 1), "unit": "MiB", "target": "~0"},
                {"figure": f"{label}: output size, " + ("6,000 frames" if r["frames"] == TARGET_FRAMES
                                                          else "extrapolated to 6,000 frames"),
                 "value": round(extrapolated_mib(r), 1), "unit": "MiB", "target": "<= 300",
                 "note": f"{r['out_mib']:.1f} MiB for {r['frames']} frames ("
                 + ", ".join(f"{k} {v:.1f}" for k, v in r["sizes"].items())
                 + f"; bags {r['bag_maps']} maps); video pictures "
                 f"{r['video_pictures']}, dropped by the busy render worker {r['dropped']}"},
                {"figure": f"{label}: whole-drive map", "value": round(r["map_ram_mib"], 1), "unit": "MiB RAM",
                 "note": f"{r['tiles']} tiles of 128 cells, 2 layers, {r['frames'] * 0.2:.0f} m driven"},
            ]
        peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
        rows.append({"figure": "peak RSS of the benchmark process (both modes)", "value": round(peak, 1), "unit": "MiB"})
        return rows
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":  # python benchmarks/bench_long_recording.py [--quick]
    import json
    import sys
    from types import SimpleNamespace

    for row in run(SimpleNamespace(quick="--quick" in sys.argv, build_dir=Path("build/dev"))):
        print(json.dumps(row))

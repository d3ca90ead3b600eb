"""Segmentation speed on this CPU: every ERFNet inference variant, the autotuner's choice, int8, Gated-SCNN.

All timed calls of one section run round-robin (one call of each per round), so that a load burst
from other jobs on this shared machine hits every variant alike; figures are medians after
warm-up. Every row names the CPU model and its speed-relevant instruction-set flags.

- ERFNet per variant (see segmentation/variants.py: plain, nchw, frozen, frozen-ofi, bf16 where
  the CPU has it, int8) and thread count, at two network inputs: 640x400 (the paper's) and the
  shipped model's 320x200 (the pipeline's default), each fed an image of the network size. The
  weights are the shipped model's (trained, so that the int8 agreement is meaningful);
- the variant ``TorchScriptSegmenter`` chose at load vs the best of the others in the same
  interleaved run: their ratio (target <= 1.05);
- bf16 and int8: pixel agreement with fp32 on held-out synthetic frames (world 7, never trained on)
  and on the real RELLIS-3D frame; int8 is calibrated on other frames of world 7 and has the target
  >= 98 % (bf16 needs no calibration and has no target of the issue's);
- the shipped path from a 1920x1200 camera image to a 1920x1200 mask, and Gated-SCNN (our
  dilated ResNet-18 regular stream, fixed-seed weights: the cost is the same as trained) through
  the shipped path and as an eager fp32 forward.
"""

from __future__ import annotations

import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "python"))

SAMPLE = REPO.parent / "shared" / "data" / "rellis3d_sample" / "frame000104-1581624663_149.jpg"
SIZES = ((640, 400), (320, 200))


def _interleaved(entries: list[dict], rounds: int, warmup: int = 2) -> None:
    """Time entries (``fn``, ``threads``) round-robin; stores ``times`` in each."""
    import torch

    for e in entries:
        torch.set_num_threads(e["threads"])
        for _ in range(warmup):
            e["fn"]()
        e["times"] = []
    for _ in range(rounds):
        for e in entries:
            torch.set_num_threads(e["threads"])  # outside the timed region
            start = time.perf_counter()
            e["fn"]()
            e["times"].append(time.perf_counter() - start)


def _camera_image() -> np.ndarray:
    from PIL import Image

    if SAMPLE.is_file():
        return np.array(Image.open(SAMPLE).convert("RGB"))
    return np.random.default_rng(0).integers(0, 256, (1200, 1920, 3), dtype=np.uint8)


def _synthetic_frames(tmp: Path, count: int) -> list[np.ndarray]:
    from PIL import Image

    from hybridtrav.sim import SimConfig, simulate_sequence

    simulate_sequence(tmp / "world7", SimConfig(seed=7, frames=count, workers=1))
    paths = sorted((tmp / "world7" / "pylon_camera_node").glob("*.jpg"))
    return [np.array(Image.open(p).convert("RGB")) for p in paths]


def _demo_weights_at(size: tuple[int, int], tmp: Path) -> Path:
    """The shipped model's weights exported at network input ``size``."""
    import torch

    from hybridtrav.pipeline.build import demo_model_path
    from hybridtrav.segmentation.erfnet import ERFNet
    from hybridtrav.segmentation.export import export_module

    shipped = torch.jit.load(str(demo_model_path()))
    net = ERFNet(19)
    net.load_state_dict(shipped.net.state_dict())
    return export_module(net.eval(), tmp / f"erfnet_{size[0]}x{size[1]}.pt", "erfnet", *size)


def _variant_rows(path: Path, size, frames, real, rounds, cpu) -> list[dict]:
    """Per-variant rows at one network size, the autotuner's choice vs the best other, int8."""
    import torch
    from PIL import Image

    from hybridtrav.segmentation.autotune import paired_ratio, thread_counts
    from hybridtrav.segmentation.int8 import pixel_agreement
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter
    from hybridtrav.segmentation.variants import cpu_candidates

    tag = f"ERFNet {size[0]}x{size[1]}"
    target = "<= 0.10 s (paper GTX 960: 0.094 s)" if size == (640, 400) else ""
    tuned = TorchScriptSegmenter(path, int8_frames=frames, warmup=0)
    chosen = f"{tuned.tuning.chosen}@{tuned.tuning.threads}"
    image = torch.from_numpy(
        np.array(Image.fromarray(_camera_image()).resize(size, Image.BILINEAR))
    )
    entries, rows, built = [], [], {}
    for candidate in cpu_candidates(lambda: torch.jit.load(str(path)), "auto", frames):
        try:
            built[candidate.name] = candidate.build()
        except Exception as error:  # noqa: BLE001 - reported as a row, not a crash
            rows.append({"figure": f"{tag} {candidate.name}: not built", "value": 0.0, "unit": "",
                         "note": f"{type(error).__name__}: {error}; {cpu}"})  # fmt: skip
    for name, runner in built.items():
        for n in thread_counts():
            entries.append({"key": f"{name}@{n}", "threads": n,
                            "fn": lambda r=runner: r(image, 0, 0)})  # fmt: skip
    with torch.inference_mode():
        _interleaved(entries, rounds)
    medians = {e["key"]: statistics.median(e["times"]) for e in entries}
    for e in entries:
        rows.append({"figure": f"{tag} network input, {e['key'].replace('@', ', threads ')}",
                     "value": medians[e["key"]], "unit": "s", "target": target,
                     "note": f"median of {rounds}, min {min(e['times']):.4f} s; {cpu}"})  # fmt: skip
    others = {k: v for k, v in medians.items() if k != chosen}
    if chosen in medians and others:
        best = min(others, key=others.__getitem__)
        times = {e["key"]: e["times"] for e in entries}
        rows.append({"figure": f"{tag} autotuned choice / best other variant",
                     "value": paired_ratio(times[chosen], times[best]), "unit": "ratio",
                     "target": "<= 1.05",
                     "note": f"median of {rounds} paired per-round ratios (both timed in the same "
                             f"round: a burst of load from other processes hits both); chosen at "
                             f"load {chosen} {medians[chosen]:.4f} s, best other {best} "
                             f"{others[best]:.4f} s (ratio of medians "
                             f"{medians[chosen] / others[best]:.3f}); {cpu}"})  # fmt: skip
    # The reduced-precision variants against fp32, on frames neither was calibrated on (bf16 has no
    # calibration; the autotuner checks int8's agreement at load, bf16's only here).
    for name, target, calibrated in (("bf16", "", ""),
                                     ("int8", ">= 98", f", calibrated on {len(frames[::2])} other frames")):
        if name not in built:
            continue
        for label, check in (("held-out synthetic frames (world 7)", frames[1::2]),
                             ("the real RELLIS-3D frame", [real])):  # fmt: skip
            rows.append({"figure": f"{tag} {name} pixel agreement with fp32, {label}",
                         "value": 100.0 * pixel_agreement(built["plain"], built[name], check),
                         "unit": "%", "target": target,
                         "note": f"{len(check)} frame(s){calibrated}; {cpu}"})  # fmt: skip
    return rows


def _shipped_rows(tmp: Path, camera, small, repeats, cpu, threads: int) -> list[dict]:
    """The shipped path at camera resolution, and Gated-SCNN shipped and eager."""
    import torch

    from hybridtrav.pipeline.build import demo_model_path
    from hybridtrav.segmentation.export import export_module
    from hybridtrav.segmentation.gscnn import GSCNN
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    demo = TorchScriptSegmenter(demo_model_path())
    torch.manual_seed(0)
    net = GSCNN(19).eval()
    gscnn = TorchScriptSegmenter(export_module(net, tmp / "gscnn.pt", "gscnn"))
    x = torch.from_numpy(small).permute(2, 0, 1)[None].float() / 255

    def eager() -> None:
        with torch.no_grad():
            net(x)

    n = max(3, repeats // 4)
    entries = [
        {"figure": "ERFNet (shipped, 320x200 net) 1920x1200 image -> 1920x1200 mask",
         "fn": lambda: demo.segment(camera), "threads": demo.num_threads, "rounds": repeats,
         "target": "", "note": f"autotuned {demo.tuning.key()}; includes antialiased resize "
                               "and mask upsampling"},
        {"figure": "Gated-SCNN 640x400 shipped CPU path, one image", "fn": lambda: gscnn.segment(small),
         "threads": gscnn.num_threads, "rounds": n, "target": "paper GTX 960: 0.935 s",
         "note": f"autotuned {gscnn.tuning.key()}"},
        {"figure": "Gated-SCNN 640x400 fp32 eager network forward", "fn": eager,
         "threads": threads, "rounds": n, "target": "",
         "note": f"torch.no_grad, NCHW float32; threads {threads}"},
    ]  # fmt: skip
    for e in entries:
        _interleaved([e], e["rounds"])
    return [{"figure": e["figure"], "value": statistics.median(e["times"]), "unit": "s",
             "target": e["target"], "note": f"{e['note']}; median of {len(e['times'])}; {cpu}"}
            for e in entries]  # fmt: skip


def run(ctx) -> list[dict]:
    import torch
    from PIL import Image

    from hybridtrav.segmentation.cpu_inference import cpu_description

    cpu = cpu_description()
    rounds = 5 if ctx.quick else 15
    camera = _camera_image()
    real = np.array(Image.fromarray(camera).resize((640, 400), Image.BILINEAR))
    load = "load average %.1f at start" % os.getloadavg()[0]
    threads = torch.get_num_threads()
    rows: list[dict] = []
    with tempfile.TemporaryDirectory() as tmp:
        frames = _synthetic_frames(Path(tmp), 2 if ctx.quick else 6)
        for size in SIZES:
            path = _demo_weights_at(size, Path(tmp))
            rows += _variant_rows(path, size, frames, real, rounds, cpu)
            torch.set_num_threads(threads)
        rows += _shipped_rows(Path(tmp), camera, real, rounds, cpu, threads)
    torch.set_num_threads(threads)
    end_load = os.getloadavg()[0]
    for row in rows:
        row["note"] += f"; {load}, {end_load:.1f} at the end"
    return rows

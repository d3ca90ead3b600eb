"""Segmentation speed on this CPU: ERFNet at 640x400 through the shipped path vs fp32, and Gated-SCNN.

Rows (median wall time of single-image calls after warm-up, all variants timed round-robin;
weights are a fixed-seed initialisation, which costs the same as trained weights):
- ERFNet, shipped CPU path (TorchScriptSegmenter: bf16 where supported, channels-last, frozen and
  inference-optimised graph), a 640x400 RGB image -> 640x400 raw-id mask; target <= 0.10 s
  (the paper's GTX 960 figure is 0.094 s);
- the same from a 1920x1200 camera image to a 1920x1200 mask (what `hybridtrav evaluate` times);
- ERFNet fp32 eager (torch.no_grad, NCHW) network forward at 640x400, and the frozen fp32 path;
- Gated-SCNN (our dilated ResNet-18 regular stream) through the same shipped path and fp32 eager.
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


def _interleaved(variants: list[dict], warmup: int = 2) -> None:
    """Time all variants round-robin (one call each per round), so that a load burst from other
    jobs on this shared machine hits every variant alike; stores ``times`` in each variant."""
    import torch

    for v in variants:
        torch.set_num_threads(v["threads"])
        for _ in range(warmup):
            v["fn"]()
        v["times"] = []
    for r in range(max(v["rounds"] for v in variants)):
        for v in variants:
            if r < v["rounds"]:
                torch.set_num_threads(v["threads"])  # outside the timed region
                start = time.perf_counter()
                v["fn"]()
                v["times"].append(time.perf_counter() - start)


def _camera_image() -> np.ndarray:
    from PIL import Image

    if SAMPLE.is_file():
        return np.array(Image.open(SAMPLE).convert("RGB"))
    return np.random.default_rng(0).integers(0, 256, (1200, 1920, 3), dtype=np.uint8)


def run(ctx) -> list[dict]:
    import torch
    from PIL import Image

    from hybridtrav.segmentation.erfnet import ERFNet
    from hybridtrav.segmentation.export import export_module
    from hybridtrav.segmentation.gscnn import GSCNN
    from hybridtrav.segmentation.segmenter import TorchScriptSegmenter

    repeats = 5 if ctx.quick else 21
    camera = _camera_image()
    small = np.array(Image.fromarray(camera).resize((640, 400), Image.BILINEAR))
    rows: list[dict] = []
    load = "load average %.1f at start" % os.getloadavg()[0]
    variants: list[dict] = []
    threads = torch.get_num_threads()
    with tempfile.TemporaryDirectory() as tmp:
        for name, cls, n in (
            ("ERFNet", ERFNet, repeats),
            ("Gated-SCNN", GSCNN, max(3, repeats // 4)),
        ):
            torch.manual_seed(0)
            net = cls(19).eval()
            path = export_module(
                net, Path(tmp) / f"{name}.pt", "gscnn" if cls is GSCNN else "erfnet"
            )
            fast = TorchScriptSegmenter(path, precision="auto")
            note = f"{fast.precision}, channels-last, frozen TorchScript; torch threads {threads}"
            target = (
                "<= 0.10 s (paper GTX 960: 0.094 s)" if cls is ERFNet else "paper GTX 960: 0.935 s"
            )
            variants.append(
                {
                    "figure": f"{name} 640x400 shipped CPU path, one image",
                    "rounds": n,
                    "threads": threads,
                    "fn": lambda f=fast: f.segment(small),
                    "target": target,
                    "note": note,
                }
            )
            if cls is ERFNet:
                variants.append(
                    {
                        "figure": "ERFNet 640x400 shipped CPU path, one image, 1 thread",
                        "rounds": n,
                        "threads": 1,
                        "fn": lambda f=fast: f.segment(small),
                        "target": target,
                        "note": f"{fast.precision}, channels-last, frozen TorchScript; torch threads 1",
                    }
                )
                variants.append(
                    {
                        "figure": "ERFNet 1920x1200 image -> 1920x1200 mask, shipped path",
                        "rounds": n,
                        "threads": threads,
                        "fn": lambda f=fast: f.segment(camera),
                        "target": "",
                        "note": note + "; includes antialiased resize and mask upsampling",
                    }
                )
                fp32 = TorchScriptSegmenter(path, precision="fp32")
                variants.append(
                    {
                        "figure": "ERFNet 640x400 frozen TorchScript fp32, one image",
                        "rounds": n,
                        "threads": threads,
                        "fn": lambda f=fp32: f.segment(small),
                        "target": "",
                        "note": f"fp32 frozen + optimize_for_inference; torch threads {threads}",
                    }
                )
            x = torch.from_numpy(small).permute(2, 0, 1)[None].float() / 255

            def eager(net=net) -> None:
                with torch.no_grad():
                    net(x)

            variants.append(
                {
                    "figure": f"{name} 640x400 fp32 eager network forward",
                    "rounds": n,
                    "threads": threads,
                    "fn": eager,
                    "target": "",
                    "note": f"torch.no_grad, NCHW float32; torch threads {threads}",
                }
            )
        _interleaved(variants)
    torch.set_num_threads(threads)
    end_load = os.getloadavg()[0]
    for v in variants:
        rows.append(
            {
                "figure": v["figure"],
                "value": statistics.median(v["times"]),
                "unit": "s",
                "target": v["target"],
                "note": f"{v['note']}; median of {len(v['times'])}, min {min(v['times']):.4f} s",
            }
        )
    for row in rows:
        row["note"] += f"; {load}, {end_load:.1f} at the end"
    return rows

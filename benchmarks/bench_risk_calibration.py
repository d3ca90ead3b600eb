"""Calibration and appearance shift of the risk layers (issue 15, item 4; docs/risk.md): runs
benchmarks/risk_calibration.py (simulated worlds), risk_shift.py (the RELLIS-3D frame) and
risk_reliability_figure.py (docs/images/risk_*.png), and reports the summary figures. Drives and ERFNet
probabilities are cached under /tmp/hybridtrav_calib: the first run simulates 8 worlds (about 2 min each
on the loaded 2-core machine) and runs the network once per image; later runs take a few minutes.
``--quick``: one training and one held-out seed, no shift."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent


def _module(name: str):
    spec = importlib.util.spec_from_file_location(name, HERE / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _worst(rows, pick, better="low"):
    values = [pick(r) for r in rows]
    values = [v for v in values if v == v]
    if not values:
        return float("nan"), float("nan")
    return float(np.mean(values)), float(max(values) if better == "low" else min(values))


def run(ctx) -> list[dict]:
    calibration = _module("risk_calibration")
    argv = sys.argv
    try:
        sys.argv = ["risk_calibration.py"] + (["--train", "101", "--heldout", "131", "--shift"] if ctx.quick else [])
        calibration.main()
    finally:
        sys.argv = argv
    _module("risk_shift").main()
    _module("risk_reliability_figure").main()
    rows = json.loads((HERE / "results" / "risk_calibration_detail.json").read_text())["rows"]
    out = []
    for segmenter, name in (("oracle", "oracle"), ("torchscript", "shipped ERFNet")):
        for split in ("train", "heldout"):
            chosen = [r for r in rows if r["segmenter"] == segmenter and r["split"] == split and r["appearance"] == "default"]
            mean, worst = _worst(chosen, lambda r: r["traversable_probability"]["ece"])
            out.append({"figure": f"ECE of traversable_probability, {name}, {split} seeds ({len(chosen)}), every LIDAR cell",
                        "value": worst, "unit": "", "target": "<= 0.05 (held-out)" if split == "heldout" else "",
                        "note": f"worst of {[r['seed'] for r in chosen]}; mean {mean:.4f}"})
            mean, worst = _worst(chosen, lambda r: r["semantic_confidence"]["ece"])
            out.append({"figure": f"ECE of semantic_confidence, {name}, {split} seeds", "value": worst, "unit": "",
                        "note": f"worst; mean {mean:.4f}; cells with class evidence"})
    shifted = [r for r in rows if r["appearance"] == "shift"]
    for segmenter in ("torchscript", "torchscript_raw"):
        chosen = [r for r in shifted if r["segmenter"] == segmenter]
        label = "ERFNet" + (" (softmax as is)" if segmenter == "torchscript_raw" else "")
        for layer, mode in (("risk_cost", "risk"), ("fused_cost", "eq. 5"))[: 2 if segmenter == "torchscript" else 1]:
            _, recall = _worst(chosen, lambda r: r[layer]["lidar_camera"]["recall"], better="high")
            _, false = _worst(chosen, lambda r: r[layer]["lidar_camera"]["false_lethal"])
            target = " (target >= 0.95 / <= 0.05)" if mode == "risk" else ""
            out.append({"figure": f"appearance shift, {label}, {mode}: worst recall, LIDAR+camera cells", "value": recall,
                        "unit": "", "target": ">= 0.95" if mode == "risk" else "", "note": f"seeds {[r['seed'] for r in chosen]}{target}"})
            out.append({"figure": f"appearance shift, {label}, {mode}: worst false lethal, LIDAR+camera cells",
                        "value": false, "unit": "", "target": "<= 0.05" if mode == "risk" else ""})
    free = sum(r["lidar_only"]["free"] for r in rows)
    out.append({"figure": "LIDAR-only cells reading risk_cost 0 (all runs)", "value": free, "unit": "cells", "target": "0",
                "note": f"of {sum(r['lidar_only']['cells'] for r in rows)}; lowest risk_cost "
                        f"{min(r['lidar_only']['min_risk_cost'] for r in rows):.3f}"})
    return out

"""Simulator speed: a 100-frame (10 s) OS1-64 + camera sequence, and its parts.

The issue's target: 100 frames generated in under 2 minutes on the 2-core machine. The sequence
uses the default 200 m world, the OS1-64 and a 640x400 camera (the segmentation network's input
size; intrinsics scaled from RELLIS-3D's 1920x1200), two worker processes. Parts are timed in
this process, one frame each (median of a few), including a full-resolution 1920x1200 render.
The lower bound beside them is the time to encode and write one frame's files without simulating.
The parts are CPU seconds of one process; the sequence is reported as wall time and as CPU time
summed over its processes, with the machine's load average, because the 2 cores are shared with
other jobs and wall time then measures the neighbours as much as the simulator.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

import numpy as np


def _best(fn, repeats: int) -> float:
    """Median CPU seconds of ``fn`` (this process): robust to other tenants on a shared machine."""
    times = []
    for _ in range(repeats):
        start = time.process_time()
        fn()
        times.append(time.process_time() - start)
    return float(np.median(times))


def run(ctx) -> list[dict]:
    from hybridtrav.sim import (
        Appearance,
        PinholeCamera,
        drive_poses,
        generate_world,
        lidar_scan,
        mount,
        os1_64,
        render,
        traversability_truth,
    )
    from hybridtrav.sim import writer as W
    from hybridtrav.sim.sequence import SimConfig, simulate_sequence

    frames = 20 if ctx.quick else 100
    load_before = os.getloadavg()[0]
    rows: list[dict] = []
    start = time.process_time()
    world = generate_world(0)
    t_world = time.process_time() - start
    poses = drive_poses(world, 100)
    rng = np.random.default_rng(0)
    look = Appearance(rng)
    cam = PinholeCamera.rellis(640, 400)
    full = PinholeCamera.rellis(1920, 1200)
    t_cam = [p @ mount.t_body_camera() for p in poses]
    t_lid = [p @ mount.t_body_lidar() for p in poses]
    picks = [10, 50, 90]
    r_cam = float(
        np.median([_best(lambda k=k: render(world, cam, t_cam[k], look, rng), 1) for k in picks])
    )
    r_lidar = float(
        np.median([_best(lambda k=k: lidar_scan(world, os1_64(), t_lid[k], rng), 1) for k in picks])
    )
    r_full = _best(lambda: render(world, full, t_cam[50], look, rng), 1)
    r_truth = _best(lambda: traversability_truth(world), 1)
    view = render(world, cam, t_cam[50], look, rng)
    scan = lidar_scan(world, os1_64(), t_lid[50], rng)
    with tempfile.TemporaryDirectory() as tmp:
        r_write = _best(lambda: W.write_frame(Path(tmp), 0, 0.0, view, scan), 5)
    with tempfile.TemporaryDirectory() as tmp:
        before = os.times()
        start = time.perf_counter()
        simulate_sequence(Path(tmp), SimConfig(seed=0, frames=frames, workers=2), world=world)
        wall = time.perf_counter() - start + t_world  # world generation counted at its CPU time
        after = os.times()
    cpu = (after.user - before.user) + (after.children_user - before.children_user) + t_world
    label = f"{frames}-frame OS1-64 + 640x400 camera sequence"
    load = max(load_before, os.getloadavg()[0])
    note = (
        "default 200 m world incl. its generation, 2 worker processes, all files written; "
        f"1-min load average {load:.1f} on the 2 cores (the run itself adds 2)"
    )
    rows.append(
        {
            "figure": f"{label}, wall time",
            "value": round(wall, 1),
            "unit": "s",
            "target": "< 120 s for 100 frames" if frames == 100 else "",
            "note": note,
        }
    )
    rows.append(
        {
            "figure": f"{label}, CPU time (all processes)",
            "value": round(cpu, 1),
            "unit": "s",
            "target": "",
            "note": "user time of the parent and its workers; / 2 = wall time on 2 idle cores",
        }
    )
    rows.append(
        {
            "figure": "camera render 640x400, CPU per frame",
            "value": round(r_cam, 3),
            "unit": "s",
            "target": "",
            "note": "256k rays, median of 3 drive frames, one process",
        }
    )
    rows.append(
        {
            "figure": "camera render 1920x1200, CPU per frame",
            "value": round(r_full, 3),
            "unit": "s",
            "target": "",
            "note": "2.3M rays, RELLIS-3D full resolution, one process",
        }
    )
    rows.append(
        {
            "figure": "OS1-64 scan, CPU per frame",
            "value": round(r_lidar, 3),
            "unit": "s",
            "target": "",
            "note": "131,072 rays, median of 3 drive frames, one process",
        }
    )
    rows.append(
        {
            "figure": "encode + write one frame, CPU (lower bound)",
            "value": round(r_write, 3),
            "unit": "s",
            "target": "",
            "note": "JPEG, PNG, .bin, .label of a 640x400 frame, no simulation",
        }
    )
    rows.append(
        {
            "figure": "world generation 200 m x 200 m at 0.1 m, CPU",
            "value": round(t_world, 2),
            "unit": "s",
            "target": "",
            "note": "4M terrain nodes + obstacles + ray-caster pyramid",
        }
    )
    rows.append(
        {
            "figure": "traversability truth raster, CPU",
            "value": round(r_truth, 2),
            "unit": "s",
            "target": "",
            "note": "2001 x 2001 nodes",
        }
    )
    return rows

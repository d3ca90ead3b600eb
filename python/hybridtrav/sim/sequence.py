"""Simulate and write a whole sequence: world, drive, synchronised camera + LIDAR, odometry, truth."""

from __future__ import annotations

import multiprocessing as mp
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from hybridtrav.sim import mount
from hybridtrav.sim import writer as W
from hybridtrav.sim.appearance import Appearance
from hybridtrav.sim.camera_render import PinholeCamera, render
from hybridtrav.sim.drive import drive_poses, simulate_odometry, stamps
from hybridtrav.sim.geometry import euler_from_rotation
from hybridtrav.sim.ground_truth import DEFAULT_ROBOT, RobotLimits, traversability_truth
from hybridtrav.sim.lens import camera_mount, distorted_rays
from hybridtrav.sim.lidar import os1_64, scan, vlp_32c
from hybridtrav.sim.randomize import apply_look, photometric, style_for
from hybridtrav.sim.world import World
from hybridtrav.sim.world_gen import generate_world


@dataclass(frozen=True)
class SimConfig:
    """Everything that defines a simulated sequence (same config + seed -> identical files)."""

    seed: int = 0
    frames: int = 100
    size: float = 200.0
    resolution: float = 0.1
    width: int = 640
    height: int = 400
    speed: float = 2.0
    rate_hz: float = 10.0
    range_noise: float = 0.02
    dropout: float = 0.0
    velodyne: bool = False
    workers: int = 2
    appearance: str = "default"  # default | randomized | shift (sim/randomize.py)
    extra_hazards: int = 0  # logs, people, ponds, rubble beside the drive (sim/hazards.py)


# Read by the frame workers; set before they fork so the world is shared copy-on-write.
_JOB: dict = {}


def _render_frame(k: int) -> int:
    """Render, scan and write frame ``k``; its noise comes from its own Generator (order-free)."""
    j = _JOB
    rng = np.random.default_rng([j["seed"], 3, k])
    view = render(j["world"], j["camera"], j["t_cam"][k], j["appearance"], rng, rays=j["rays"])
    photo = j["style"].photo(k)
    if photo is not None:  # its own Generator: the LIDAR noise below stays the same
        view.rgb = photometric(view.rgb, photo, j["style"].frame_rng(k))
    os1_scan = scan(j["world"], j["os1"], j["t_lidar"][k], rng)
    vel_scan = (
        scan(j["world"], j["vel"], j["t_lidar"][k] @ _t_lidar_velodyne(), rng) if j["vel"] else None
    )
    W.write_frame(j["out"], k, float(j["times"][k]), view, os1_scan, vel_scan)
    return k


def simulate_sequence(
    out: Path,
    config: SimConfig = SimConfig(),
    world: World | None = None,
    progress: Callable[[int], None] | None = None,
) -> dict:
    """Generate ``config.frames`` frames into ``out`` (RELLIS-3D layout); return timing figures (s)."""
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise FileExistsError(f"--out {out} exists and is not a folder")
    style = style_for(config.appearance, config.seed)  # ValueError for an unknown preset, early
    t_start = time.perf_counter()
    if world is None:
        world = generate_world(
            config.seed, config.size, config.resolution, extra_hazards=config.extra_hazards
        )
    t_world = time.perf_counter() - t_start
    if config.workers < 1:
        raise ValueError(f"workers must be >= 1, got {config.workers}")
    rng = np.random.default_rng([config.seed, 1])
    appearance = Appearance(np.random.default_rng([config.seed, 2]))
    if style.look is not None:
        apply_look(appearance, style.look)
    t_body_camera, t_lidar_camera = camera_mount(style.camera)
    camera = PinholeCamera.rellis().scaled(config.width, config.height)
    rays = distorted_rays(camera, style.camera.k1, style.camera.k2)
    os1 = os1_64(range_noise=config.range_noise, dropout=config.dropout)
    vel = (
        vlp_32c(range_noise=config.range_noise, dropout=config.dropout) if config.velodyne else None
    )
    body = drive_poses(world, config.frames, config.speed, config.rate_hz)
    times = stamps(config.frames, config.rate_hz)
    t_lidar, t_cam = body @ mount.t_body_lidar(), body @ t_body_camera
    odom, cov = simulate_odometry(body, rng)
    t_frames = time.perf_counter()
    _JOB.clear()
    _JOB.update(
        seed=config.seed,
        world=world,
        camera=camera,
        appearance=appearance,
        style=style,
        rays=rays,
        os1=os1,
        vel=vel,
        t_cam=t_cam,
        t_lidar=t_lidar,
        times=times,
        out=out,
    )
    try:
        workers = min(config.workers, config.frames)
        if workers > 1 and "fork" in mp.get_all_start_methods():
            with mp.get_context("fork").Pool(workers) as pool:
                for done, _ in enumerate(pool.imap_unordered(_render_frame, range(config.frames))):
                    if progress:
                        progress(done)
        else:
            for k in range(config.frames):
                _render_frame(k)
                if progress:
                    progress(k)
    finally:
        _JOB.clear()
    t_frames = time.perf_counter() - t_frames
    # the robot the pipeline defaults to: one definition of lethal for truth and map (docs/lethal.md)
    truth = traversability_truth(world, RobotLimits.from_robot(DEFAULT_ROBOT, world.terrain.resolution))
    eul = np.array([euler_from_rotation(p[:3, :3]) for p in odom])
    meta = {
        "generator": "hybridtrav.sim",
        "config": {  # output is worker-free; defaults added later are left out (files as before them)
            k: v
            for k, v in asdict(config).items()
            if k != "workers" and (k, v) not in (("appearance", "default"), ("extra_hazards", 0))
        },
        "frames": config.frames,
        "lidar": {
            "name": os1.name,
            "beams": os1.beams,
            "columns": os1.columns,
            "max_range": os1.max_range,
            "frame": "x forward, y left, z up",
        },
        "camera": {
            "width": camera.width,
            "height": camera.height,
            "fx": camera.fx,
            "fy": camera.fy,
            "cx": camera.cx,
            "cy": camera.cy,
            "distortion": (
                "none"
                if style.camera.k1 == style.camera.k2 == 0.0
                else {"model": "radial k1 k2", "k1": style.camera.k1, "k2": style.camera.k2}
            ),
        },
        "T_body_lidar": mount.t_body_lidar().tolist(),
        "T_body_camera": t_body_camera.tolist(),
        "T_lidar_camera": t_lidar_camera.tolist(),
        "features": world.features,
    }
    W.write_static(
        out,
        meta,
        **{
            "poses.txt": W.kitti_lines(t_lidar),
            "poses_body.txt": W.kitti_lines(body),
            "times.txt": "".join(f"{s:.6f}\n" for s in times).encode(),
            "camera_info.txt": f"{camera.fx:.6f} {camera.fy:.6f} {camera.cx:.6f} {camera.cy:.6f}\n".encode(),
            "transforms.yaml": W.transforms_yaml(t_lidar_camera),
            "odometry.txt": W.odometry_text(times, odom, cov, eul),
            "ground_truth.npz": W.npz_bytes(
                height=world.terrain.heights,
                surface_height=world.surface_height,
                ground_class=world.terrain.classes,
                class_id=truth.class_id,
                traversability=truth.cost,
                lethal=truth.lethal,
                origin=np.array(world.terrain.origin),
                resolution=np.array(world.terrain.resolution),
                limits=np.array(
                    [
                        truth.limits.max_slope_deg,
                        truth.limits.max_step_m,
                        truth.limits.slope_window_m,
                        truth.limits.step_window_m,
                    ]
                ),
            ),
        },
    )
    total = time.perf_counter() - t_start
    return {
        "world_s": t_world,
        "frames_s": t_frames,
        "total_s": total,
        "per_frame_s": t_frames / config.frames,
    }


def _t_lidar_velodyne() -> np.ndarray:
    """The VLP-32C sits 0.1 m under the Ouster on the same mast, same axes (a simulator choice)."""
    out = np.eye(4)
    out[2, 3] = -0.1
    return out

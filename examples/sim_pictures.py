"""Render the README pictures of the simulator: a camera frame, its label image and a bird's-eye view.

Usage: ``PYTHONPATH=python python examples/sim_pictures.py [--seed 0] [--frame 30] [--out docs/images]``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import cv2
import numpy as np
from hybridtrav.semantics import ontology
from hybridtrav.sim import (
    Appearance,
    PinholeCamera,
    drive_poses,
    generate_world,
    mount,
    render,
)


def birdseye(world, pose_xy, half_extent: float = 60.0, pixels: int = 900) -> np.ndarray:
    """RGB top view around ``pose_xy``: class colours shaded by the terrain's hillshade."""
    xs = np.linspace(pose_xy[0] - half_extent, pose_xy[0] + half_extent, pixels)
    ys = np.linspace(pose_xy[1] + half_extent, pose_xy[1] - half_extent, pixels)
    gx, gy = np.meshgrid(xs, ys)
    cls = world.class_at(gx, gy)
    gxs, gys = world.terrain.gradient(gx, gy)
    normal = np.stack([-3 * gxs, -3 * gys, np.ones_like(gxs)], -1)  # relief exaggerated 3x
    normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
    light = np.array([-0.5, 0.5, 0.7]) / np.linalg.norm([-0.5, 0.5, 0.7])
    shade = 0.35 + 0.65 * np.clip(normal @ light, 0, 1)
    rgb = ontology.colorize(cls).astype(np.float64) * shade[..., None]
    return np.clip(rgb, 0, 255).astype(np.uint8)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--frame", type=int, default=30)
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--out", type=Path, default=Path("docs/images"))
    args = parser.parse_args()
    world = generate_world(args.seed)
    poses = drive_poses(world, args.frame + 1)
    camera = PinholeCamera.rellis().scaled(args.width, args.width * 1200 // 1920)
    pose_cam = poses[args.frame] @ mount.t_body_camera()
    rng = np.random.default_rng(args.seed)
    view = render(world, camera, pose_cam, Appearance(rng), rng)
    args.out.mkdir(parents=True, exist_ok=True)
    cv2.imwrite(str(args.out / "sim_frame.png"), cv2.cvtColor(view.rgb, cv2.COLOR_RGB2BGR))
    cv2.imwrite(
        str(args.out / "sim_label.png"),
        cv2.cvtColor(ontology.colorize(view.label), cv2.COLOR_RGB2BGR),
    )
    top = birdseye(world, poses[args.frame][:2, 3] + np.array([20.0, 0.0]))
    # Mark the drive: the poses so far as white dots.
    for p in drive_poses(world, 200)[::5]:
        u = int((p[0, 3] - (poses[args.frame][0, 3] + 20.0 - 60.0)) / 120.0 * 899)
        v = int(((poses[args.frame][1, 3] + 60.0) - p[1, 3]) / 120.0 * 899)
        if 0 <= u < 900 and 0 <= v < 900:
            cv2.circle(top, (u, v), 3, (255, 255, 255), -1)
    cv2.imwrite(str(args.out / "sim_birdseye.png"), cv2.cvtColor(top, cv2.COLOR_RGB2BGR))
    print(f"wrote {args.out}/sim_frame.png, sim_label.png, sim_birdseye.png")


if __name__ == "__main__":
    main()

"""Pinhole camera model and renderer: an RGB image and its exact class-id label image.

Camera frame: OpenCV optical (x right, y down, z forward). Pixel (u, v) = (column, row) with
integer coordinates at pixel centres, so a camera-frame point (X, Y, Z) lands at
``u = fx X / Z + cx``, ``v = fy Y / Z + cy``. Every pixel is one ray through its centre, cast in the
world; the label is the raw class id of the surface that ray hits (sky 7 for rays that leave the
world upwards, void 0 for rays that pass the world's edge below the horizon). No distortion.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from hybridtrav.sim.appearance import Appearance
from hybridtrav.sim.semantics import raw
from hybridtrav.sim.world import World

RELLIS_INTRINSICS = (2813.643275, 2808.326079, 969.285772, 624.049972, 1920, 1200)


@dataclass(frozen=True)
class PinholeCamera:
    """Intrinsics in pixels (fx, fy, cx, cy) for an image of width x height pixels."""

    fx: float
    fy: float
    cx: float
    cy: float
    width: int
    height: int

    def __post_init__(self) -> None:
        if self.width < 1 or self.height < 1 or not (self.fx > 0 and self.fy > 0):
            raise ValueError(f"camera needs positive size and focal lengths, got {self}")

    @staticmethod
    def rellis(width: int = 1920, height: int = 1200) -> PinholeCamera:
        """RELLIS-3D's Basler intrinsics, scaled to ``width`` x ``height``."""
        return PinholeCamera(*RELLIS_INTRINSICS).scaled(width, height)

    def scaled(self, width: int, height: int) -> PinholeCamera:
        """The same camera at another image size (pixel-centre convention: c' = (c + 0.5) s - 0.5)."""
        if width < 1 or height < 1:
            raise ValueError(f"image size must be positive, got {width}x{height}")
        sx, sy = width / self.width, height / self.height
        return PinholeCamera(
            self.fx * sx,
            self.fy * sy,
            (self.cx + 0.5) * sx - 0.5,
            (self.cy + 0.5) * sy - 0.5,
            width,
            height,
        )

    def matrix(self) -> np.ndarray:
        """The 3x3 intrinsic matrix K."""
        return np.array([[self.fx, 0, self.cx], [0, self.fy, self.cy], [0, 0, 1.0]])

    def project(self, points_camera: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Project (N, 3) camera-frame points: return (N, 2) pixel (u, v) and depth Z (N,)."""
        p = np.asarray(points_camera, dtype=np.float64).reshape(-1, 3)
        z = p[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            uv = np.stack(
                [self.fx * p[:, 0] / z + self.cx, self.fy * p[:, 1] / z + self.cy], axis=1
            )
        return uv, z

    def pixel_rays(self) -> np.ndarray:
        """(height * width, 3) unit camera-frame rays through the pixel centres, row-major (read-only)."""
        return _pixel_rays(self)


@lru_cache(maxsize=4)
def _pixel_rays(camera: PinholeCamera) -> np.ndarray:
    u, v = np.meshgrid(
        np.arange(camera.width, dtype=np.float64), np.arange(camera.height, dtype=np.float64)
    )
    d = np.stack(
        [(u - camera.cx) / camera.fx, (v - camera.cy) / camera.fy, np.ones_like(u)], axis=-1
    ).reshape(-1, 3)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    d.flags.writeable = False
    return d


@dataclass
class Rendering:
    """rgb (H, W, 3) uint8, label (H, W) uint8 raw ids, depth (H, W) float32 metres along the ray (inf = none)."""

    rgb: np.ndarray
    label: np.ndarray
    depth: np.ndarray


def render(
    world: World,
    camera: PinholeCamera,
    t_world_camera: np.ndarray,
    appearance: Appearance,
    rng: np.random.Generator,
    max_range: float = 400.0,
    pixel_noise: float = 2.5,
    rays: np.ndarray | None = None,
) -> Rendering:
    """Render the view from the camera pose ``t_world_camera`` (4x4): texture, shading, sky, labels.

    ``rays``: camera-frame unit rays per pixel instead of the pinhole's (a distorted lens,
    sim/lens.py)."""
    t_world_camera = np.asarray(t_world_camera, dtype=np.float64)
    if t_world_camera.shape != (4, 4):
        raise ValueError(f"t_world_camera must be a 4x4 matrix, got shape {t_world_camera.shape}")
    rays = camera.pixel_rays() if rays is None else rays
    if rays.shape != (camera.width * camera.height, 3):
        raise ValueError(
            f"rays must have shape ({camera.width * camera.height}, 3), got {rays.shape}"
        )
    dirs = rays @ t_world_camera[:3, :3].T
    hits = world.raycast(t_world_camera[:3, 3], dirs, max_range, grid=(camera.height, camera.width))
    n = len(dirs)
    rgb = np.zeros((n, 3))
    label = hits.class_id.copy()
    h = hits.hit
    kinds = np.full(n, -1)
    if len(world.primitives):
        kinds = np.where(
            hits.primitive >= 0, world.primitives.kind[np.maximum(hits.primitive, 0)], -1
        )
    rgb[h] = appearance.surface(
        hits.class_id[h], hits.points[h], hits.normal[h], hits.t[h], kinds[h]
    )
    # Still water mirrors the sky: blend in the sky seen along the reflected ray.
    for name, mirror in (("water", 0.55), ("puddle", 0.4)):
        m = h & (hits.class_id == raw(name))
        if m.any():
            n_ = hits.normal[m]
            reflected = dirs[m] - 2.0 * (dirs[m] * n_).sum(1, keepdims=True) * n_
            rgb[m] = (1 - mirror) * rgb[m] + mirror * appearance.sky(reflected)
    miss = ~h
    rgb[miss] = appearance.sky(dirs[miss])
    label[miss & (dirs[:, 2] >= 0)] = raw("sky")
    label[miss & (dirs[:, 2] < 0)] = raw("void")
    if pixel_noise > 0:
        rgb += rng.standard_normal(rgb.shape, dtype=np.float32) * np.float32(pixel_noise)
    shape = (camera.height, camera.width)
    return Rendering(
        rgb=np.clip(rgb, 0, 255).astype(np.uint8).reshape(*shape, 3),
        label=label.reshape(shape),
        depth=hits.t.astype(np.float32).reshape(shape),
    )

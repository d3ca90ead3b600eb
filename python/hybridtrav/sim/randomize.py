"""Domain randomisation of the simulated camera, and a fixed "appearance shift" for evaluation.

A network trained on one fixed look of the synthetic world learns that look: on the real RELLIS-3D
frame the shipped model turns trees and bushes into sky and grass. Randomising what does not
change the class of a pixel (colours, textures, light, sky, haze, the camera's response and the
camera's pose and lens) makes it learn what does. Three presets (``SimConfig.appearance``):

- ``default``: the fixed look; outputs are bit-identical to the simulator without this module;
- ``randomized``: per sequence, a look (per-class colour gains, texture scale and grain, sun
  direction, ambient/direct light, sky tint and cloud cover, haze or fog) and a camera (height
  +-0.2 m, pitch 0-12 degrees, radial lens distortion k1, k2); per frame, the camera response
  (exposure, gamma, white balance, sensor noise, motion blur, JPEG quality);
- ``shift``: one fixed, different look for domain-shift evaluation: low evening sun, autumn
  vegetation, overcast sky, fog, a darker and noisier camera (geometry unchanged).

Everything is drawn from Generators seeded by the sequence seed (look ``[seed, 4]``, camera
``[seed, 6]``, frame ``k`` ``[seed, 5, k]``), separate from the LIDAR's, so scans are unchanged.
Labels come from the same rays as the colours: photometric changes never alter a label, and a
camera change moves labels and pixels together.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import cv2
import numpy as np

from hybridtrav.sim.appearance import Appearance
from hybridtrav.sim.mount import CAMERA_PITCH_DEG

__all__ = ["PRESETS", "Look", "CameraGeometry", "Photo", "Style", "style_for", "photometric"]

PRESETS = ("default", "randomized", "shift")
_VEGETATION = (3, 4, 19)  # grass, tree, bush


@dataclass(frozen=True)
class Look:
    """The world's look: multiplies and replaces the :class:`Appearance` defaults."""

    class_gain: dict[int, tuple[float, float, float]] = field(default_factory=dict)
    texture_scale: float = 1.0
    grain_gain: float = 1.0
    sun_elevation_deg: float = 57.1  # the default sun (0.45, 0.3, 0.84)
    sun_azimuth_deg: float = 33.7
    ambient: float = 0.38
    direct: float = 0.72
    horizon: tuple[float, float, float] = (196.0, 210.0, 226.0)
    zenith: tuple[float, float, float] = (78.0, 124.0, 196.0)
    cloud_threshold: float = 0.1
    cloud_cover: float = 0.8
    haze_m: float = 450.0
    haze_colour: tuple[float, float, float] = (196.0, 210.0, 226.0)


@dataclass(frozen=True)
class CameraGeometry:
    """The camera on the robot (height offset from the default mount, pitch) and its lens."""

    height_offset_m: float = 0.0
    pitch_deg: float = CAMERA_PITCH_DEG
    k1: float = 0.0
    k2: float = 0.0


@dataclass(frozen=True)
class Photo:
    """The camera's response for one frame. ``noise_sigma`` in 8-bit levels, blur in pixels."""

    exposure: float = 1.0
    gamma: float = 1.0
    white_balance: tuple[float, float, float] = (1.0, 1.0, 1.0)
    noise_sigma: float = 0.0
    blur_px: float = 0.0
    blur_angle_deg: float = 0.0
    jpeg_quality: int = 100  # 100: no extra JPEG pass (the writer's own stays)


def draw_look(rng: np.random.Generator) -> Look:
    from hybridtrav.sim.appearance import CLASS_LOOK

    gains = {}
    for cid in sorted(CLASS_LOOK):
        overall = np.exp(rng.normal(0.0, 0.15))
        gains[cid] = tuple(float(overall * g) for g in np.exp(rng.normal(0.0, 0.10, 3)))
    tint = np.exp(rng.normal(0.0, 0.08, (2, 3))) * rng.uniform(0.8, 1.15)
    horizon = np.clip(np.array(Look.horizon) * tint[0], 0, 255)
    fog = rng.random() < 0.25
    haze_m = rng.uniform(25.0, 90.0) if fog else np.exp(rng.uniform(np.log(60), np.log(1500)))
    grey = rng.uniform(150.0, 225.0)
    return Look(
        class_gain=gains,
        texture_scale=float(np.exp(rng.uniform(np.log(0.6), np.log(1.7)))),
        grain_gain=float(rng.uniform(0.5, 1.6)),
        sun_elevation_deg=float(rng.uniform(12.0, 80.0)),
        sun_azimuth_deg=float(rng.uniform(0.0, 360.0)),
        ambient=float(rng.uniform(0.25, 0.55)),
        direct=float(rng.uniform(0.45, 0.9)),
        horizon=tuple(horizon),
        zenith=tuple(np.clip(np.array(Look.zenith) * tint[1], 0, 255)),
        cloud_threshold=float(rng.uniform(-0.3, 0.5)),
        cloud_cover=float(rng.uniform(0.0, 1.0)),
        haze_m=float(haze_m),
        haze_colour=(grey, grey, grey + 5.0) if fog else tuple(horizon),
    )


def draw_camera(rng: np.random.Generator) -> CameraGeometry:
    return CameraGeometry(
        height_offset_m=float(rng.uniform(-0.2, 0.2)),
        pitch_deg=float(rng.uniform(0.0, 12.0)),
        k1=float(rng.uniform(-0.25, 0.05)),
        k2=float(rng.uniform(-0.02, 0.05)),
    )


def draw_photo(rng: np.random.Generator) -> Photo:
    blur = rng.random() < 0.4
    return Photo(
        exposure=float(np.exp(rng.uniform(np.log(0.6), np.log(1.5)))),
        gamma=float(rng.uniform(0.8, 1.25)),
        white_balance=tuple(float(g) for g in np.exp(rng.normal(0.0, 0.06, 3))),
        noise_sigma=float(rng.uniform(0.5, 7.0)),
        blur_px=float(rng.uniform(1.0, 7.0)) if blur else 0.0,
        blur_angle_deg=float(rng.uniform(0.0, 180.0)),
        jpeg_quality=int(rng.integers(30, 96)),
    )


SHIFT_LOOK = Look(
    class_gain={c: (1.35, 1.0, 0.65) for c in _VEGETATION},  # autumn: yellow-brown vegetation
    sun_elevation_deg=10.0,
    sun_azimuth_deg=200.0,
    ambient=0.30,
    direct=0.60,
    horizon=(182.0, 180.0, 178.0),
    zenith=(132.0, 140.0, 158.0),
    cloud_threshold=-0.2,
    cloud_cover=1.0,
    haze_m=70.0,
    haze_colour=(172.0, 172.0, 176.0),
)
SHIFT_PHOTO = Photo(
    exposure=0.8, gamma=1.1, white_balance=(1.08, 1.0, 0.9), noise_sigma=4.0, jpeg_quality=70
)


def apply_look(appearance: Appearance, look: Look) -> Appearance:
    """Set ``look`` on ``appearance`` (in place) and return it."""

    def scaled(entry, cid):
        base, alt, amp, fine_m, coarse_m = entry
        gain = np.asarray(look.class_gain.get(cid, (1.0, 1.0, 1.0)))
        return (
            tuple(np.clip(np.asarray(base) * gain, 0, 255)),
            tuple(np.clip(np.asarray(alt) * gain, 0, 255)),
            amp * look.grain_gain,
            fine_m * look.texture_scale,
            coarse_m * look.texture_scale,
        )

    appearance.looks = {cid: scaled(e, cid) for cid, e in appearance.looks.items()}
    appearance.bark = scaled(appearance.bark, -1)
    el, az = np.radians(look.sun_elevation_deg), np.radians(look.sun_azimuth_deg)
    appearance.sun = np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
    appearance.ambient, appearance.direct = look.ambient, look.direct
    appearance.horizon, appearance.zenith = np.array(look.horizon), np.array(look.zenith)
    appearance.cloud_threshold, appearance.cloud_cover = look.cloud_threshold, look.cloud_cover
    appearance.haze_m, appearance.haze_colour = look.haze_m, np.array(look.haze_colour)
    return appearance


@dataclass(frozen=True)
class Style:
    """What one sequence uses: its preset, look, camera and how each frame's response is drawn."""

    preset: str
    seed: int
    look: Look | None = None
    camera: CameraGeometry = CameraGeometry()

    def photo(self, k: int) -> Photo | None:
        """Frame ``k``'s camera response (None: the default, untouched image)."""
        if self.preset == "randomized":
            return draw_photo(np.random.default_rng([self.seed, 5, k]))
        if self.preset == "shift":
            return SHIFT_PHOTO
        return None

    def frame_rng(self, k: int) -> np.random.Generator:
        return np.random.default_rng([self.seed, 7, k])


def style_for(preset: str, seed: int) -> Style:
    """The :class:`Style` of ``preset`` for a sequence seed (ValueError for an unknown preset)."""
    if preset not in PRESETS:
        raise ValueError(f"appearance must be one of {', '.join(PRESETS)}, got {preset!r}")
    if preset == "randomized":
        look = draw_look(np.random.default_rng([seed, 4]))
        return Style(preset, seed, look, draw_camera(np.random.default_rng([seed, 6])))
    return Style(preset, seed, SHIFT_LOOK if preset == "shift" else None)


def photometric(rgb: np.ndarray, photo: Photo, rng: np.random.Generator) -> np.ndarray:
    """Apply a camera response to an (H, W, 3) uint8 image (a new array; labels are untouched)."""
    x = rgb.astype(np.float32) / 255.0
    x *= np.asarray(photo.white_balance, np.float32) * np.float32(photo.exposure)
    x = np.clip(x, 0.0, 1.0) ** np.float32(photo.gamma)
    if photo.blur_px >= 1.0:
        size = int(np.ceil(photo.blur_px)) | 1
        kernel = np.zeros((size, size), np.float32)
        c, a = size // 2, np.radians(photo.blur_angle_deg)
        dx, dy = 0.5 * photo.blur_px * np.cos(a), 0.5 * photo.blur_px * np.sin(a)
        p0 = (int(round(c - dx)), int(round(c - dy)))
        p1 = (int(round(c + dx)), int(round(c + dy)))
        cv2.line(kernel, p0, p1, 1.0, 1)
        x = cv2.filter2D(x, -1, kernel / kernel.sum(), borderType=cv2.BORDER_REFLECT)
    if photo.noise_sigma > 0:
        x += rng.standard_normal(x.shape, dtype=np.float32) * np.float32(photo.noise_sigma / 255.0)
    out = (np.clip(x, 0.0, 1.0) * 255.0 + 0.5).astype(np.uint8)
    if photo.jpeg_quality < 100:
        quality = [cv2.IMWRITE_JPEG_QUALITY, int(photo.jpeg_quality)]
        ok, data = cv2.imencode(".jpg", np.ascontiguousarray(out[..., ::-1]), quality)
        if not ok:
            raise RuntimeError("JPEG encoding failed")
        out = np.ascontiguousarray(cv2.imdecode(data, cv2.IMREAD_COLOR)[..., ::-1])
    return out

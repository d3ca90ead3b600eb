"""How each class looks to the simulated camera: base colours, world-space textures and the sky.

Textures are periodic noise tiles (made once per seed with an FFT, so they tile seamlessly) sampled
at world coordinates: each class mixes a base and an alternate colour by a coarse tile and adds a
fine grain whose amplitude fades with distance (a cheap guard against aliasing shimmer).
"""

from __future__ import annotations

import numpy as np

from hybridtrav.sim.objects import CYLINDER

# raw id -> (base RGB, alternate RGB, fine-grain amplitude, fine texel size m, coarse texel size m)
CLASS_LOOK: dict[int, tuple[tuple[int, int, int], tuple[int, int, int], float, float, float]] = {
    3: ((62, 98, 36), (118, 128, 58), 0.40, 0.015, 0.25),  # grass
    1: ((128, 98, 66), (156, 126, 90), 0.22, 0.02, 0.3),  # dirt
    33: ((74, 57, 40), (56, 46, 34), 0.16, 0.03, 0.3),  # mud
    10: ((58, 58, 61), (76, 76, 80), 0.28, 0.01, 0.4),  # asphalt
    23: ((168, 165, 158), (142, 140, 134), 0.12, 0.015, 0.5),  # concrete
    34: ((128, 118, 104), (84, 80, 76), 0.55, 0.04, 0.08),  # rubble
    6: ((56, 84, 104), (70, 100, 120), 0.05, 0.05, 0.5),  # water
    31: ((104, 100, 92), (126, 134, 142), 0.06, 0.03, 0.2),  # puddle
    4: ((38, 74, 30), (62, 96, 40), 0.55, 0.03, 0.15),  # tree canopy (trunks: _BARK)
    19: ((86, 118, 44), (124, 128, 52), 0.50, 0.03, 0.12),  # bush
    18: ((150, 138, 118), (120, 110, 94), 0.15, 0.02, 0.3),  # fence
    15: ((100, 72, 46), (76, 56, 38), 0.30, 0.02, 0.1),  # log
    17: ((176, 48, 44), (60, 56, 70), 0.10, 0.05, 0.3),  # person
    8: ((48, 70, 124), (36, 52, 96), 0.06, 0.05, 1.0),  # vehicle
}
_BARK = ((84, 62, 42), (60, 46, 34), 0.35, 0.02, 0.06)
_DEFAULT = ((128, 128, 128), (100, 100, 100), 0.2, 0.05, 0.5)
SUN = np.array([0.45, 0.3, 0.84]) / np.linalg.norm([0.45, 0.3, 0.84])
HORIZON = np.array([196.0, 210.0, 226.0])
ZENITH = np.array([78.0, 124.0, 196.0])
TILE = 256


def _periodic_noise(rng: np.random.Generator, size: int, exponent: float) -> np.ndarray:
    """A (size, size) periodic noise tile with a 1/f^exponent spectrum, scaled to [-1, 1]."""
    f = np.fft.fftfreq(size)
    k = np.hypot(*np.meshgrid(f, f))
    k[0, 0] = 1.0
    spectrum = (
        rng.standard_normal((size, size)) + 1j * rng.standard_normal((size, size))
    ) / k**exponent
    spectrum[0, 0] = 0
    tile = np.real(np.fft.ifft2(spectrum))
    return (tile / np.abs(tile).max()).astype(np.float32)


class Appearance:
    """Per-class colours and textures for one world (deterministic given the Generator)."""

    def __init__(self, rng: np.random.Generator) -> None:
        self.fine = _periodic_noise(rng, TILE, 0.6)
        self.coarse = _periodic_noise(rng, TILE, 1.4)
        self.clouds = _periodic_noise(rng, TILE, 1.6)
        # The look of the world; sim/randomize.py replaces these for domain randomisation.
        self.looks = CLASS_LOOK
        self.bark = _BARK
        self.default_look = _DEFAULT
        self.sun = SUN
        self.ambient, self.direct = 0.38, 0.72
        self.horizon, self.zenith = HORIZON, ZENITH
        self.haze_m, self.haze_colour = 450.0, HORIZON
        self.cloud_threshold, self.cloud_cover = 0.1, 0.8
        self.cloud_colour = np.array([236.0, 238.0, 242.0])

    @staticmethod
    def _sample(tile: np.ndarray, u: np.ndarray, v: np.ndarray) -> np.ndarray:
        iu = np.floor(u).astype(np.int64) % TILE
        iv = np.floor(v).astype(np.int64) % TILE
        return tile[iv, iu]

    def surface(self, class_id, points, normal, distance, prim_kind) -> np.ndarray:
        """(N, 3) float RGB of hit points: texture by class, Lambert shading, distance haze."""
        n = len(class_id)
        rgb = np.zeros((n, 3))
        # Texture coordinates: ground/horizontal surfaces use (x, y), walls use (x + y, z).
        steep = np.abs(normal[:, 2]) < 0.5
        su = points[:, 0] + np.where(steep, points[:, 1], 0.0)
        sv = np.where(steep, points[:, 2], points[:, 1])
        bark = prim_kind == CYLINDER
        for cid in np.unique(class_id):
            for is_bark in (False, True):
                m = (class_id == cid) & (bark == is_bark)
                if not m.any():
                    continue
                look = self.looks.get(int(cid), self.default_look)
                base, alt, amp, fine_m, coarse_m = self.bark if is_bark and cid == 4 else look
                mix = 0.5 + 0.5 * self._sample(self.coarse, su[m] / coarse_m, sv[m] / coarse_m)
                grain = self._sample(self.fine, su[m] / fine_m, sv[m] / fine_m)
                colour = np.asarray(base) * (1 - mix[:, None]) + np.asarray(alt) * mix[:, None]
                fade = np.exp(-distance[m] / 30.0)
                rgb[m] = colour * (1.0 + amp * grain * fade)[:, None]
        light = self.ambient + self.direct * np.clip(normal @ self.sun, 0.0, None)
        rgb *= light[:, None]
        haze = 1.0 - np.exp(-distance / self.haze_m)
        return rgb * (1 - haze[:, None]) + self.haze_colour * haze[:, None]

    def sky(self, directions: np.ndarray) -> np.ndarray:
        """(N, 3) float RGB of the sky seen along world directions (gradient plus clouds)."""
        up = np.clip(directions[:, 2], 0.0, 1.0)
        g = np.clip(up / 0.6, 0.0, 1.0) ** 0.7
        rgb = self.horizon * (1 - g[:, None]) + self.zenith * g[:, None]
        scale = 1.0 / (up + 0.08)
        c = self._sample(
            self.clouds, directions[:, 0] * scale * 40.0, directions[:, 1] * scale * 40.0
        )
        cover = np.clip((c - self.cloud_threshold) * 2.5, 0.0, 1.0)[:, None] * self.cloud_cover
        return rgb * (1 - cover) + self.cloud_colour * cover

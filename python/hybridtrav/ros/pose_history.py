"""Recent robot poses from Odometry / PoseWithCovarianceStamped messages, looked up by stamp.

Samples are kept for `history` seconds. A lookup between two samples interpolates the pose
(lerp + slerp, `interpolate_transform`) and takes the covariance of the nearer sample; a lookup
at a sample's stamp returns that sample exactly. A lookup newer than every sample waits up to
`timeout` seconds for a newer one (the pose usually arrives a little after the cloud it belongs
to), then raises `TransformError`. Thread-safe: messages arrive on one thread, lookups on others.
"""

from __future__ import annotations

import bisect
import threading

import numpy as np

from hybridtrav.io.transform_buffer import TransformError, interpolate_transform


class PoseHistory:
    """Timed samples of one pose (T_parent_child) with covariances; `lookup` by stamp."""

    def __init__(self, history: float = 10.0, tolerance: float = 0.0) -> None:
        if not history > 0:
            raise ValueError(f"history must be > 0 seconds, got {history}")
        self.history, self.tolerance = float(history), float(tolerance)
        self._stamps: list[float] = []
        self._poses: list[np.ndarray] = []
        self._covariances: list[np.ndarray | None] = []
        self._changed = threading.Condition()

    def add(self, stamp: float, pose: np.ndarray, covariance: np.ndarray | None) -> None:
        """Add one sample (out-of-order samples are sorted in; a repeated stamp replaces)."""
        with self._changed:
            index = bisect.bisect_left(self._stamps, stamp)
            if index < len(self._stamps) and self._stamps[index] == stamp:
                self._poses[index], self._covariances[index] = pose, covariance
            else:
                self._stamps.insert(index, stamp)
                self._poses.insert(index, pose)
                self._covariances.insert(index, covariance)
            cut = bisect.bisect_left(self._stamps, self._stamps[-1] - self.history)
            del self._stamps[:cut], self._poses[:cut], self._covariances[:cut]
            self._changed.notify_all()

    def lookup(self, stamp: float, timeout: float = 0.0) -> tuple[np.ndarray, np.ndarray | None]:
        """(pose, covariance) at `stamp`; waits up to `timeout` s for a newer sample if needed."""
        with self._changed:
            self._changed.wait_for(
                lambda: bool(self._stamps) and self._stamps[-1] >= stamp - self.tolerance,
                timeout=timeout,
            )
            return self._at(stamp)

    def _at(self, stamp: float) -> tuple[np.ndarray, np.ndarray | None]:
        stamps = self._stamps
        if not stamps:
            raise TransformError("no pose received yet")
        index = bisect.bisect_left(stamps, stamp)
        if index < len(stamps) and stamps[index] == stamp:
            return self._poses[index], self._covariances[index]
        if 0 < index < len(stamps):
            t0, t1 = stamps[index - 1], stamps[index]
            fraction = (stamp - t0) / (t1 - t0)
            nearer = index if fraction >= 0.5 else index - 1
            pose = interpolate_transform(self._poses[index - 1], self._poses[index], fraction)
            return pose, self._covariances[nearer]
        nearest = 0 if index == 0 else len(stamps) - 1
        if abs(stamps[nearest] - stamp) <= self.tolerance:
            return self._poses[nearest], self._covariances[nearest]
        raise TransformError(
            f"no pose at t={stamp:.6f} s: poses known from {stamps[0]:.6f} to {stamps[-1]:.6f} s"
        )

"""A small TF buffer: a tree of frames, static and timed edges, interpolated lookups.

Each frame has one parent (as in ROS TF). Timed edges keep their samples sorted by stamp; a lookup
between two samples interpolates the translation linearly and the rotation by slerp; a lookup
outside the samples takes the nearest one when it is within `tolerance` seconds, and otherwise
raises `TransformError` naming the frames, the time asked for and the time span known.
"""

from __future__ import annotations

import bisect

import numpy as np

from hybridtrav.io.ros_geometry import (
    StampedTransform,
    quaternion_to_rotation,
    rotation_to_quaternion,
)


class TransformError(LookupError):
    """A transform cannot be looked up: unknown frame, frames not connected, or time not covered."""


def interpolate_transform(a: np.ndarray, b: np.ndarray, fraction: float) -> np.ndarray:
    """The rigid transform `fraction` of the way from `a` (0) to `b` (1): lerp + slerp."""
    qa, qb = rotation_to_quaternion(a[:3, :3]), rotation_to_quaternion(b[:3, :3])
    dot = float(np.dot(qa, qb))
    if dot < 0.0:  # take the short way round
        qb, dot = -qb, -dot
    if dot > 0.9995:
        q = qa + fraction * (qb - qa)
    else:
        angle = np.arccos(dot)
        q = (np.sin((1 - fraction) * angle) * qa + np.sin(fraction * angle) * qb) / np.sin(angle)
    result = np.eye(4)
    result[:3, :3] = quaternion_to_rotation(*q)
    result[:3, 3] = (1 - fraction) * a[:3, 3] + fraction * b[:3, 3]
    return result


class _Edge:
    """Samples of T_parent_child over time (or one static value)."""

    def __init__(self, parent: str, static: bool) -> None:
        self.parent = parent
        self.static = static
        self.stamps: list[float] = []
        self.matrices: list[np.ndarray] = []

    def add(self, stamp: float, matrix: np.ndarray) -> None:
        if self.static:
            self.stamps, self.matrices = [stamp], [matrix]
            return
        index = bisect.bisect_left(self.stamps, stamp)
        if index < len(self.stamps) and self.stamps[index] == stamp:
            self.matrices[index] = matrix  # a repeated stamp replaces the sample
            return
        self.stamps.insert(index, stamp)
        self.matrices.insert(index, matrix)

    def at(self, stamp: float, tolerance: float, child: str) -> np.ndarray:
        if self.static:
            return self.matrices[0]
        index = bisect.bisect_left(self.stamps, stamp)
        if index < len(self.stamps) and self.stamps[index] == stamp:
            return self.matrices[index]
        if 0 < index < len(self.stamps):
            t0, t1 = self.stamps[index - 1], self.stamps[index]
            return interpolate_transform(
                self.matrices[index - 1], self.matrices[index], (stamp - t0) / (t1 - t0)
            )
        nearest = 0 if index == 0 else len(self.stamps) - 1
        if abs(self.stamps[nearest] - stamp) <= tolerance:
            return self.matrices[nearest]
        raise TransformError(
            f"no transform {self.parent} -> {child} at t={stamp:.6f} s: known from "
            f"{self.stamps[0]:.6f} "
            f"to {self.stamps[-1]:.6f} s (tolerance {tolerance} s)"
        )


class TransformBuffer:
    """Frames and their transforms; `lookup(target, source, stamp)` returns T_target_source."""

    def __init__(self, tolerance: float = 0.1) -> None:
        if not tolerance >= 0:
            raise ValueError(f"tolerance must be >= 0 seconds, got {tolerance}")
        self.tolerance = tolerance
        self._edges: dict[str, _Edge] = {}  # child -> edge to its parent

    @property
    def frames(self) -> list[str]:
        """Every frame named so far, sorted."""
        return sorted(set(self._edges) | {edge.parent for edge in self._edges.values()})

    def add(self, transform: StampedTransform, static: bool = False) -> None:
        """Add T_parent_child at its stamp; a static transform holds at every time."""
        parent, child = transform.parent, transform.child
        if not parent or not child or parent == child:
            raise ValueError(
                f"a transform needs two different frame names, got {parent!r} -> {child!r}"
            )
        edge = self._edges.get(child)
        if edge is not None and edge.parent != parent:
            raise ValueError(
                f"frame {child!r} already has parent {edge.parent!r}; "
                f"cannot also be a child of {parent!r}"
            )
        if edge is None:
            edge = self._edges[child] = _Edge(parent, static)
        elif edge.static != static:
            raise ValueError(f"frame {child!r} is published both as static and as timed")
        edge.add(float(transform.stamp), np.asarray(transform.matrix, dtype=np.float64))

    def root_of(self, frame: str) -> str:
        """The top-most ancestor of `frame` (the frame itself when it has no parent)."""
        return self._chain(frame)[-1]

    def _chain(self, frame: str) -> list[str]:
        chain = [frame]
        while chain[-1] in self._edges:
            chain.append(self._edges[chain[-1]].parent)
            if len(chain) > len(self._edges) + 1:
                raise TransformError(f"the transform tree has a loop through {frame!r}")
        return chain

    def _to_ancestor(self, chain: list[str], ancestor: str, stamp: float) -> np.ndarray:
        matrix = np.eye(4)
        for frame in chain[: chain.index(ancestor)]:
            matrix = self._edges[frame].at(stamp, self.tolerance, frame) @ matrix
        return matrix

    def lookup(self, target: str, source: str, stamp: float) -> np.ndarray:
        """T_target_source at `stamp` seconds (maps points in `source` into `target`)."""
        known = self.frames
        for frame in (target, source):
            if frame not in known:
                raise TransformError(f"unknown frame {frame!r}; known frames: {known}")
        if target == source:
            return np.eye(4)
        source_chain, target_chain = self._chain(source), self._chain(target)
        common = next((f for f in source_chain if f in target_chain), None)
        if common is None:
            raise TransformError(
                f"frames {target!r} and {source!r} are not connected by any transforms"
            )
        T_common_source = self._to_ancestor(source_chain, common, stamp)
        T_common_target = self._to_ancestor(target_chain, common, stamp)
        return np.linalg.inv(T_common_target) @ T_common_source

"""Shared pytest fixtures: the real RELLIS-3D sample frame and the repository root."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]


def _rellis_sample_dir() -> Path:
    override = os.environ.get("HYBRIDTRAV_RELLIS_SAMPLE")
    if override:
        return Path(override)
    return REPO_ROOT.parent / "shared" / "data" / "rellis3d_sample"


@pytest.fixture(scope="session")
def repo_root() -> Path:
    return REPO_ROOT


@pytest.fixture(scope="session")
def rellis_sample_dir() -> Path:
    """The real RELLIS-3D frame 000104 (image, label, Ouster/Velodyne scans, calibration).

    In CI the data must be there (shared/ lies beside the clone), so its absence fails the test
    there; elsewhere the test is skipped with the reason.
    """
    path = _rellis_sample_dir()
    if not (path / "camera_info.txt").is_file():
        message = f"RELLIS-3D sample not found at {path} (set HYBRIDTRAV_RELLIS_SAMPLE)"
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return path

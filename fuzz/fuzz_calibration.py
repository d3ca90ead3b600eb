"""Fuzz ``load_calibration``: camera_info.txt and transforms.yaml from the fuzz bytes."""

import atheris
import numpy as np

import common

common.quiet()
with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav.datasets.rellis3d import load_calibration


def test_one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    info = fdp.ConsumeBytes(fdp.ConsumeIntInRange(0, 64))
    common.scratch_file("camera_info.txt", info)
    common.scratch_file("transforms.yaml", fdp.ConsumeBytes(fdp.remaining_bytes()))
    try:
        calibration = load_calibration(common.scratch_dir())
    except common.REFUSALS:
        return
    # accepted: the result must be a proper calibration
    assert calibration.K[0, 0] > 0 and calibration.K[1, 1] > 0
    R = calibration.T_camera_lidar[:3, :3]
    assert abs(float(np.linalg.det(R)) - 1.0) < 1e-6


if __name__ == "__main__":
    common.run(test_one_input)

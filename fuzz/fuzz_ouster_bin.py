"""Fuzz the RELLIS-3D binary readers: ``read_ouster_bin`` and ``read_point_labels``."""

import atheris

import common

with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav.datasets.rellis3d import read_ouster_bin, read_point_labels


def test_one_input(data: bytes) -> None:
    path = common.scratch_file("scan.bin", data)
    try:
        points = read_ouster_bin(path)
        assert points.shape == (len(data) // 16, 4) and points.dtype.name == "float32"
    except common.REFUSALS:
        assert len(data) % 16
    try:
        labels = read_point_labels(path)
        assert labels.shape == (len(data) // 4,)
    except common.REFUSALS:
        assert len(data) % 4


if __name__ == "__main__":
    common.run(test_one_input)

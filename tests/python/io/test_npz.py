"""Grid archives whose members are not .npy arrays are refused (a crash found by fuzz_npz)."""

from __future__ import annotations

import zipfile

import numpy as np
import pytest

from hybridtrav import GridMap
from hybridtrav.io.npz import load_grid_npz, save_grid_npz


def test_member_that_is_not_an_array(tmp_path):
    grid = GridMap(length=(1.0, 1.0), resolution=0.5)
    grid.add_layer("elevation", fill=1.0)
    good = save_grid_npz(tmp_path / "good.npz", grid)
    bad = tmp_path / "bad.npz"
    with zipfile.ZipFile(good) as source, zipfile.ZipFile(bad, "w") as target:
        for item in source.infolist():
            if item.filename == "layers.npy":
                target.writestr("layers", b"not an array")  # numpy returns raw bytes for it
            else:
                target.writestr(item, source.read(item))
    with pytest.raises(ValueError, match=r"members \['layers'\] are not arrays"):
        load_grid_npz(bad)
    assert np.array_equal(load_grid_npz(good).grid["elevation"], grid["elevation"])

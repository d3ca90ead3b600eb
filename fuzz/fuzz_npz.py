"""Fuzz ``load_grid_npz`` with arbitrary archive bytes (zip members, headers, pickles)."""

import atheris

import common

with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav.io.npz import load_grid_npz


def test_one_input(data: bytes) -> None:
    path = common.scratch_file("grid.npz", data)
    try:
        loaded = load_grid_npz(path)
    except common.REFUSALS:
        return
    for name in loaded.grid.layers:
        assert loaded.grid[name].shape == loaded.grid.shape


if __name__ == "__main__":
    common.run(test_one_input)

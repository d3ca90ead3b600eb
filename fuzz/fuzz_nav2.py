"""Fuzz the nav2 map reader: a map YAML and its image, both from the fuzz bytes."""

import atheris

import common

common.quiet()
with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav.io.nav2 import read_nav2_map


def test_one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    text = fdp.ConsumeBytes(fdp.ConsumeIntInRange(0, 512))
    common.scratch_file("m.pgm", fdp.ConsumeBytes(fdp.remaining_bytes()))
    path = common.scratch_file("map.yaml", text)
    try:
        loaded = read_nav2_map(path)
    except common.REFUSALS:
        return
    assert loaded.resolution > 0 and loaded.occupancy.ndim == 2


if __name__ == "__main__":
    common.run(test_one_input)

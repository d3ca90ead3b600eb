"""Fuzz the ROS message conversions: PointCloud2, Image and CompressedImage built from fuzz bytes.

The messages are plain namespaces with the fields the converters read (as rosbags messages have),
so the layout numbers (width, steps, offsets, datatypes) are as hostile as the bytes.
"""

import types

import atheris

import common

common.quiet()
with atheris.instrument_imports(include=["hybridtrav"]):
    from hybridtrav.io.ros_image import IMAGE_ENCODINGS, compressed_image_to_rgb, image_to_rgb
    from hybridtrav.io.ros_pointcloud import pointcloud2_to_points

ENCODINGS = sorted(IMAGE_ENCODINGS) + ["yuv422", ""]
NAMES = ["x", "y", "z", "intensity", "t", "ring", "x"]


def pointcloud(fdp) -> types.SimpleNamespace:
    fields = [
        types.SimpleNamespace(
            name=fdp.PickValueInList(NAMES),
            offset=fdp.ConsumeIntInRange(-4, 40),
            datatype=fdp.ConsumeIntInRange(0, 9),
            count=fdp.ConsumeIntInRange(0, 3),
        )
        for _ in range(fdp.ConsumeIntInRange(0, 5))
    ]
    return types.SimpleNamespace(
        height=fdp.ConsumeIntInRange(-1, 4), width=fdp.ConsumeIntInRange(-1, 64),
        point_step=fdp.ConsumeIntInRange(-1, 48), row_step=fdp.ConsumeIntInRange(-1, 4096),
        is_bigendian=fdp.ConsumeBool(), fields=fields, data=fdp.ConsumeBytes(fdp.ConsumeIntInRange(0, 4096)),
    )


def image(fdp) -> types.SimpleNamespace:
    return types.SimpleNamespace(
        height=fdp.ConsumeIntInRange(-1, 32), width=fdp.ConsumeIntInRange(-1, 32),
        step=fdp.ConsumeIntInRange(-1, 300), encoding=fdp.PickValueInList(ENCODINGS),
        is_bigendian=fdp.ConsumeBool(), data=fdp.ConsumeBytes(fdp.ConsumeIntInRange(0, 4096)),
    )


def test_one_input(data: bytes) -> None:
    fdp = atheris.FuzzedDataProvider(data)
    kind = fdp.ConsumeIntInRange(0, 2)
    try:
        if kind == 0:
            cloud = pointcloud2_to_points(pointcloud(fdp))
            assert cloud.xyz.ndim == 2 and cloud.xyz.shape[1] == 3
        elif kind == 1:
            rgb = image_to_rgb(image(fdp))
            assert rgb.ndim == 3 and rgb.shape[2] == 3
        else:
            message = types.SimpleNamespace(format="jpeg", data=fdp.ConsumeBytes(fdp.remaining_bytes()))
            rgb = compressed_image_to_rgb(message)
            assert rgb.ndim == 3 and rgb.shape[2] == 3
    except common.REFUSALS:
        return


if __name__ == "__main__":
    common.run(test_one_input)

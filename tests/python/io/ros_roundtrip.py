"""Shared by the ROS message tests of this folder: a message through rosbags' serializer and back."""

from __future__ import annotations


def roundtrip(factory, message):
    """Serialize and deserialize through rosbags, as a bag or the wire would."""
    store, msgtype = factory.typestore, message.__msgtype__
    if factory.ros1:
        return store.deserialize_ros1(store.serialize_ros1(message, msgtype), msgtype)
    return store.deserialize_cdr(store.serialize_cdr(message, msgtype), msgtype)

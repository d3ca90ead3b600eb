"""Stamps split into (sec, nanosec) exactly, also at Unix-epoch magnitudes."""

from hybridtrav.io.ros_common import seconds_to_sec_nanosec


def test_unix_time_stamp_splits_exactly():
    assert seconds_to_sec_nanosec(1581624663.25) == (1581624663, 250000000)
    assert seconds_to_sec_nanosec(2.0) == (2, 0)
    assert seconds_to_sec_nanosec(0.9999999999) == (1, 0)

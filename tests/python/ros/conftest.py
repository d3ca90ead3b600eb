"""The ROS master the node tests share: rospy joins one master per process, so there is one per session."""

from __future__ import annotations

import os

import pytest


@pytest.fixture(scope="session")
def master(tmp_path_factory):
    rospy = pytest.importorskip("rospy", reason="ROS 1 is not installed")
    from hybridtrav.ros.launcher import RosMaster

    with RosMaster(home=tmp_path_factory.mktemp("ros")) as ros_master:
        saved = {
            k: os.environ.get(k) for k in ("ROS_MASTER_URI", "ROS_IP", "ROS_HOME", "ROS_LOG_DIR")
        }
        os.environ.update({k: ros_master.env[k] for k in saved})
        rospy.init_node("hybridtrav_test", anonymous=True, disable_signals=True)
        yield ros_master
        rospy.signal_shutdown("tests done")
        for key, value in saved.items():
            os.environ.pop(key, None) if value is None else os.environ.__setitem__(key, value)

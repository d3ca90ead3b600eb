<?xml version="1.0"?>
<!-- A minimal ROS 1 package around the hybridtrav node, so that roslaunch can find it:
     put this folder on ROS_PACKAGE_PATH (see docs/ros.md). The node itself is the Python package
     hybridtrav (python -m hybridtrav.ros); nothing here is built. -->
<package format="2">
  <name>hybridtrav_ros</name>
  <version>0.1.0</version>
  <description>Hybrid semantic + geometric traversability cost maps (hybridtrav) as a ROS 1 node.</description>
  <maintainer email="hybridtrav@example.org">hybridtrav</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
</package>

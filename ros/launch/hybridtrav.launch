<!-- hybridtrav cost-map node. Needs this repository's ros/ folder on ROS_PACKAGE_PATH and
     HYBRIDTRAV_PYTHON set to a Python that imports hybridtrav and rospy (see docs/ros.md).

     On a robot:     roslaunch ros/launch/hybridtrav.launch cloud:=/ouster/points image:=/camera/image_color
     RELLIS-3D bag:  roslaunch ros/launch/hybridtrav.launch use_sim_time:=true pose_source:=odometry map_frame:=odom
                     then rosbag play with its clock option (the topic defaults below are RELLIS-3D's names)
-->
<launch>
  <arg name="config" default="" doc="project YAML config (hybridtrav pipeline settings); empty = shipped defaults"/>
  <arg name="mode" default="live" doc="live (timer-driven generation) or replay (a map per cloud)"/>
  <arg name="segmentation" default="torchscript" doc="torchscript, oracle (needs the labels topic) or none"/>
  <arg name="cloud" default="/os1_cloud_node/points"/>
  <arg name="image" default="/pylon_camera_node/image_raw"/>
  <arg name="image_compressed" default="false" doc="true when image is a sensor_msgs/CompressedImage topic"/>
  <arg name="camera_info" default="/pylon_camera_node/camera_info"/>
  <arg name="labels" default="/pylon_camera_node/labels"/>
  <arg name="pose_source" default="tf" doc="tf (map -> lidar), odometry, or pose (PoseWithCovarianceStamped)"/>
  <arg name="pose_topic" default="/odometry/filtered"/>
  <arg name="map_frame" default="map"/>
  <arg name="generation_period" default="0.2" doc="s between cost-map generations (live mode)"/>
  <arg name="use_sim_time" default="false" doc="true with rosbag play -/-clock"/>
  <arg name="rviz" default="false"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="hybridtrav_ros" type="hybridtrav_node" name="hybridtrav" output="screen" required="true">
    <param name="mode" value="$(arg mode)"/>
    <param name="cloud_topic" value="$(arg cloud)"/>
    <param name="image_topic" value="$(arg image)"/>
    <param name="image_compressed" value="$(arg image_compressed)"/>
    <param name="camera_info_topic" value="$(arg camera_info)"/>
    <param name="labels_topic" value="$(arg labels)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="pose_topic" value="$(arg pose_topic)"/>
    <param name="map_frame" value="$(arg map_frame)"/>
    <param name="generation_period" value="$(arg generation_period)"/>
    <param name="config" value="$(arg config)" if="$(eval config != '')"/>
    <rosparam param="config_overrides" subst_value="true">
      segmentation: {kind: $(arg segmentation)}
    </rosparam>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz" args="-d $(dirname)/../rviz/hybridtrav.rviz"/>
</launch>

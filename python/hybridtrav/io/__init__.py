"""File formats and message conversions: nav2 map files, .npz archives, ROS bags, ROS message <-> numpy.

Modules (imported on demand, so that `import hybridtrav.io` stays cheap and rosbags stays optional):
`atomic` (atomic file/folder outputs), `ros_messages` (every ROS message conversion, client-library
free), `ros_types` (rosbags typestores with grid_map_msgs), `nav2` (map_server YAML + image),
`npz` (all layers + geometry), `bag_writer` (OccupancyGrid + GridMap bags), `transform_buffer`
(TF tree with interpolation). See docs/io.md for the formats and conventions.
"""

"""hybridtrav's ROS interface: a ROS 1 (rospy) node around the one Pipeline.

- `core.NodeCore`: the node's logic with no ROS client library (messages -> Frames -> pipeline,
  results -> output messages, drop counters); a ROS 2 node can reuse it with an rclpy factory.
- `node.CostMapNode` / `node.run_node`: the rospy shell (subscriptions, TF, publishers, shutdown).
- `rospy_factory.RospyFactory`: the `MessageFactory` that makes rospy messages.
- `params.NodeParams`: the node's `~` parameters. Nothing here imports rospy until a node starts.
See docs/ros.md.
"""

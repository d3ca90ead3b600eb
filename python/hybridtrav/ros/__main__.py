"""`python -m hybridtrav.ros [ROS remappings, __name:=..., _param:=value]`: run the ROS 1 node."""

import sys

from hybridtrav.ros.node import run_node

if __name__ == "__main__":
    sys.exit(run_node(sys.argv))

"""The thesis's nodes on real ROS (docs/ros.md): a link per middleware, the node runner, the sim as
the robot, and the launcher behind `nlgraph run --ros2` and `nlgraph node`.

Nothing here is imported by the in-process path: ROS stays an optional extra (`nlgraph[ros2]`).
"""

from __future__ import annotations

TRANSPORTS = {"ros2": "ROS 2", "ros1": "ROS 1"}  # each transport and how the messages name it


def require(transport: str) -> None:
    """Raise ImportError, saying what to install, when this Python cannot run `transport`."""
    import importlib.util

    if transport == "ros2" and importlib.util.find_spec("rclpy") is None:
        raise ImportError("ROS 2 is not installed (rclpy): pip install 'nlgraph[ros2]'")
    if transport == "ros1" and importlib.util.find_spec("rospy") is None:
        from nlgraph.ros.ros1 import HOW_TO_GET_ROSPY

        raise ImportError(HOW_TO_GET_ROSPY)


def open_link(transport: str, name: str, domain: int | None = None):
    """A middleware link for the node called `name` (on ROS 2 `domain`, else ROS_DOMAIN_ID's);
    ImportError says what to install."""
    if transport == "ros2":
        from nlgraph.ros.ros2 import Ros2Link

        return Ros2Link(name, domain)
    if transport == "ros1":
        from nlgraph.ros.ros1 import Ros1Link

        return Ros1Link(name)
    raise ValueError(f"unknown transport {transport!r}: one of {', '.join(TRANSPORTS)}")

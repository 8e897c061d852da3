"""The ROS 1 link: rospy from Debian's packages (Noetic's), one node per process, TCPROS with
TCP_NODELAY (it takes the latency tail from ~4 ms to ~0.25 ms), queues deep enough that a sim
faster than real time drops nothing. rospy imports only under Debian's own Python (docs/ros.md)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from nlgraph.ros.link import Link

HOW_TO_GET_ROSPY = ("ROS 1's rospy is not importable from this Python. It comes from Debian's packages "
                    "(apt-get install python3-rospy python3-rosmaster python3-std-msgs python3-geometry-msgs "
                    "python3-sensor-msgs python3-nav-msgs python3-rosgraph-msgs) and imports only under Debian's "
                    "/usr/bin/python3: /usr/bin/python3 -m venv --system-site-packages .venv-ros1 && "
                    ".venv-ros1/bin/pip install . (docs/ros.md)")


class Ros1Link(Link):
    def __init__(self, name: str):
        try:
            import rosgraph
            import rospy
        except ImportError:
            raise ImportError(HOW_TO_GET_ROSPY) from None
        if not rosgraph.is_master_online():  # rospy would wait for one for ever, saying little
            raise ConnectionError(f"no ROS master answers at {rosgraph.get_master_uri()}: start `roscore`, "
                                  "or set ROS_MASTER_URI to the rover's master")
        super().__init__(name)
        self._rospy = rospy
        # our own signal handling (the runner's), our own clock (/clock is read by the runner)
        rospy.init_node(name, anonymous=False, disable_signals=True, disable_rosout=True, disable_rostime=True)
        self.open_publishers()

    def close(self) -> None:
        self._rospy.signal_shutdown("nlgraph: the node is done")

    def _create_publisher(self, topic: str, cls, depth: int):
        return self._rospy.Publisher(topic, cls, queue_size=depth, tcp_nodelay=True)

    def _subscribe(self, topic: str, cls, callback: Callable[[Any], None], depth: int) -> None:
        self._rospy.Subscriber(topic, cls, callback, queue_size=depth, tcp_nodelay=True)

    def _subscriber_count(self, publisher) -> int:
        return publisher.get_num_connections()

    def stamp(self, t: float):
        return self._rospy.Time.from_sec(max(0.0, t))

    def seconds(self, stamp) -> float:
        return stamp.to_sec()

    def topics(self) -> dict[str, list[str]]:
        """ROS 1 names its types `pkg/Type`; shown here as ROS 2 does (`pkg/msg/Type`) to compare."""
        return {name: [kind.replace("/", "/msg/", 1)] for name, kind in self._rospy.get_published_topics()}

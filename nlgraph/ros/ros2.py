"""The ROS 2 link: rclpy from the PyPI wheels, one node in its own context, spun by a thread."""

from __future__ import annotations

import math
import sys
import threading
from collections.abc import Callable
from typing import Any

from nlgraph.ros.link import Link


class Ros2Link(Link):
    def __init__(self, name: str, domain: int | None = None):
        try:
            import rclpy
            from builtin_interfaces.msg import Time
            from rclpy.executors import SingleThreadedExecutor
        except ImportError as exc:
            raise ImportError(f"ROS 2 is not installed ({exc.name}): pip install 'nlgraph[ros2]'") from None
        super().__init__(name)
        self._rclpy = rclpy
        self._Time = Time
        self.context = rclpy.Context()
        rclpy.init(context=self.context, args=[], domain_id=domain)
        self.node = rclpy.create_node(name, context=self.context, start_parameter_services=False,
                                      enable_rosout=False)
        self.open_publishers()
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name=f"ros2-{name}", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception as error:  # the context shut down under the executor, or worse: say which
            if self.context.ok():
                print(f"nlgraph {self.name}: ROS 2 stopped delivering ({error.__class__.__name__}: {error})",
                      file=sys.stderr, flush=True)

    def close(self) -> None:
        try:
            self._executor.shutdown(timeout_sec=1.0)
            self.node.destroy_node()
            self._rclpy.shutdown(context=self.context)
        except Exception:
            pass  # already shut down (a signal's default handler)
        self._thread.join(timeout=2.0)

    def _create_publisher(self, topic: str, cls, depth: int):
        return self.node.create_publisher(cls, topic, depth)

    def _subscribe(self, topic: str, cls, callback: Callable[[Any], None], depth: int) -> None:
        self.node.create_subscription(cls, topic, callback, depth)

    def _subscriber_count(self, publisher) -> int:
        return publisher.get_subscription_count()

    def stamp(self, t: float):
        sec = int(math.floor(t))
        return self._Time(sec=sec, nanosec=min(999_999_999, int(round((t - sec) * 1e9))))

    def seconds(self, stamp) -> float:
        return stamp.sec + stamp.nanosec * 1e-9

    def topics(self) -> dict[str, list[str]]:
        return {name: types for name, types in self.node.get_topic_names_and_types()}

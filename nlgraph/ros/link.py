"""What a middleware link does, whichever ROS it is on: the thesis's topics as JSON text, the rover's
hardware topics as standard messages. ROS 1 and ROS 2 share the message packages' Python layout
(`sensor_msgs.msg.Range` …) and field names; a subclass adds only how to publish, subscribe and
stamp (nlgraph/ros/ros1.py, ros2.py).

Callbacks arrive on the middleware's threads; a link only hands them on (the runner queues them for
the node's own thread). Units change here and only here: the nodes work in inches and degrees,
ROS messages carry metres and radians (REP 103).
"""

from __future__ import annotations

import importlib
from abc import ABC, abstractmethod
import json
import math
import sys
from collections.abc import Callable
from typing import Any

import numpy as np

from nlgraph.sim.sensors import CONE_DEGREES
from nlgraph.ros.topics import IN_TO_M, json_default, message_type, publishers_of, range_limits

SONAR_FIELD_OF_VIEW = math.radians(CONE_DEGREES)  # the sim's cone


def message_class(kind: str):
    """`sensor_msgs/msg/Range` (or ROS 1's `sensor_msgs/Range`) → the class."""
    package, name = kind.split("/")[0], kind.split("/")[-1]
    return getattr(importlib.import_module(f"{package}.msg"), name)


def _yaw(q) -> float:
    return math.degrees(math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)))


def _set_yaw(q, heading_deg: float) -> None:
    half = math.radians(heading_deg) / 2
    q.z, q.w = math.sin(half), math.cos(half)


class Link(ABC):
    """Subclasses provide `_create_publisher(topic, cls, depth)`, `_subscribe(topic, cls, callback,
    depth)`, `stamp(t)`, `seconds(stamp)`, `close()` and `topics()`."""

    def __init__(self, name: str):
        self.name = name
        self._publishers: dict[str, Any] = {}
        self.subscribed: set[str] = set()  # topic names, with their leading slash

    def open_publishers(self) -> None:
        """Every publisher this node will use, made at start: discovery runs while the nodes start,
        and no first message (an `achieved`, a pan command) is lost to a publisher made late."""
        for topic in publishers_of(self.name):
            self._publisher(topic)

    def _publisher(self, topic: str):
        publisher = self._publishers.get(topic)
        if publisher is None:
            kind, depth = message_type(topic)
            publisher = self._publishers[topic] = self._create_publisher(topic, message_class(kind), depth)
        return publisher

    def _on(self, topic: str, convert: Callable[[Any], None]) -> None:
        kind, depth = message_type(topic)

        def guarded(message) -> None:
            # a bad message must not take the middleware's thread down with it: say so and go on
            try:
                convert(message)
            except Exception as error:
                print(f"nlgraph {self.name}: a message on {topic} was not understood "
                      f"({error.__class__.__name__}: {error})", file=sys.stderr, flush=True)
        self._subscribe(topic, message_class(kind), guarded, depth)
        self.subscribed.add("/" + topic.lstrip("/"))

    def listened(self, topic: str) -> bool:
        """Whether anyone subscribes to this node's `topic` now (so work only they need can be skipped)."""
        return self._subscriber_count(self._publisher(topic)) > 0

    def matched(self) -> dict[str, int]:
        """How many subscribers each of this node's publishers is connected to now."""
        return {"/" + topic.lstrip("/"): self._subscriber_count(publisher) for topic, publisher in self._publishers.items()}

    @abstractmethod
    def _create_publisher(self, topic: str, cls, depth: int):
        """A publisher of `cls` messages on `topic`, keeping `depth` messages."""

    @abstractmethod
    def _subscribe(self, topic: str, cls, callback: Callable[[Any], None], depth: int) -> None:
        """Call `callback` (on the middleware's thread) with each `cls` message on `topic`."""

    @abstractmethod
    def _subscriber_count(self, publisher) -> int:
        """Subscribers a publisher is connected to (discovery done for them)."""

    @abstractmethod
    def stamp(self, t: float):
        """The middleware's time stamp for `t` seconds."""

    @abstractmethod
    def seconds(self, stamp) -> float:
        """A time stamp back in seconds."""

    def _header(self, message, t: float, frame: str) -> None:
        message.header.stamp = self.stamp(t)
        message.header.frame_id = frame

    # ---- the thesis's topics: the node messages as JSON text
    def publish_json(self, topic: str, message: dict) -> None:
        self._publisher(topic).publish(message_class("std_msgs/String")(data=json.dumps(message, default=json_default)))

    def subscribe_json(self, topic: str, callback: Callable[[dict], None]) -> None:
        self._on(topic, lambda m: callback(json.loads(m.data)))

    # ---- time
    def publish_clock(self, t: float) -> None:
        self._publisher("/clock").publish(message_class("rosgraph_msgs/Clock")(clock=self.stamp(t)))

    def on_clock(self, callback: Callable[[float], None]) -> None:
        self._on("/clock", lambda m: callback(self.seconds(m.clock)))

    # ---- hardware, the node side
    def send_cmd_vel(self, speed_in: float, turn_rate: float) -> None:
        message = message_class("geometry_msgs/Twist")()
        message.linear.x = speed_in * IN_TO_M
        message.angular.z = turn_rate
        self._publisher("/cmd_vel").publish(message)

    def send_pan(self, t: float, pan_deg: float, tilt_deg: float) -> None:
        self._publisher("/pan_tilt/command").publish(self._joints(t, pan_deg, tilt_deg))

    def on_imu(self, callback: Callable[[dict], None]) -> None:
        self._on("/imu/data", lambda m: callback({
            "heading": _yaw(m.orientation), "yaw_rate": m.angular_velocity.z,
            "accel_forward": m.linear_acceleration.x / IN_TO_M, "accel_left": m.linear_acceleration.y / IN_TO_M}))

    def on_odom(self, callback: Callable[[float], None]) -> None:
        self._on("/odom", lambda m: callback(m.twist.twist.linear.x / IN_TO_M))

    def on_range(self, callback: Callable[[str, float], None]) -> None:
        def reader(name: str) -> Callable[[Any], None]:
            return lambda m: callback(name, m.range / IN_TO_M)
        for name in ("front", "back", "pan"):
            self._on(f"/ultrasonic/{name}", reader(name))

    def on_image(self, callback: Callable[[np.ndarray], None]) -> None:
        self._on("/camera/image_raw",
                 lambda m: callback(np.frombuffer(bytes(m.data), np.uint8).reshape(m.height, m.width, 3)))

    # ---- hardware, the robot side (the sim node; a real rover's driver)
    def on_cmd_vel(self, callback: Callable[[float, float], None]) -> None:
        self._on("/cmd_vel", lambda m: callback(m.linear.x / IN_TO_M, m.angular.z))

    def on_pan(self, callback: Callable[[float, float], None]) -> None:
        def convert(m) -> None:
            pan, tilt = m.position
            callback(math.degrees(pan), math.degrees(tilt))
        self._on("/pan_tilt/command", convert)

    def publish_range(self, t: float, name: str, inches: float) -> None:
        cls = message_class("sensor_msgs/Range")
        low, high = range_limits()
        message = cls(radiation_type=cls.ULTRASOUND, field_of_view=SONAR_FIELD_OF_VIEW, min_range=low,
                      max_range=high, range=inches * IN_TO_M)
        self._header(message, t, f"sonar_{name}")
        self._publisher(f"/ultrasonic/{name}").publish(message)

    def publish_imu(self, t: float, imu: dict) -> None:
        message = message_class("sensor_msgs/Imu")()
        self._header(message, t, "base_link")
        _set_yaw(message.orientation, imu["heading"])
        message.angular_velocity.z = imu["yaw_rate"]
        message.linear_acceleration.x = imu["accel_forward"] * IN_TO_M
        message.linear_acceleration.y = imu["accel_left"] * IN_TO_M
        self._publisher("/imu/data").publish(message)

    def publish_odom(self, t: float, pose: tuple[float, float, float], encoder_speed: float, yaw_rate: float) -> None:
        message = message_class("nav_msgs/Odometry")()
        self._header(message, t, "odom")
        message.child_frame_id = "base_link"
        x, y, heading = pose
        message.pose.pose.position.x, message.pose.pose.position.y = x * IN_TO_M, y * IN_TO_M
        _set_yaw(message.pose.pose.orientation, heading)
        message.twist.twist.linear.x = encoder_speed * IN_TO_M
        message.twist.twist.angular.z = yaw_rate
        self._publisher("/odom").publish(message)

    def publish_joints(self, t: float, pan_deg: float, tilt_deg: float) -> None:
        self._publisher("/joint_states").publish(self._joints(t, pan_deg, tilt_deg))

    def publish_image(self, t: float, frame: np.ndarray, jpeg: bytes | None) -> None:
        message = message_class("sensor_msgs/Image")(height=frame.shape[0], width=frame.shape[1], encoding="bgr8",
                                                       step=frame.shape[1] * 3, data=frame.tobytes())
        self._header(message, t, "camera")
        self._publisher("/camera/image_raw").publish(message)
        if jpeg is not None:
            compressed = message_class("sensor_msgs/CompressedImage")(format="jpeg", data=jpeg)
            self._header(compressed, t, "camera")
            self._publisher("/camera/image_raw/compressed").publish(compressed)

    def _joints(self, t: float, pan_deg: float, tilt_deg: float):
        message = message_class("sensor_msgs/JointState")(name=["pan", "tilt"],
                                                            position=[math.radians(pan_deg), math.radians(tilt_deg)])
        self._header(message, t, "")
        return message

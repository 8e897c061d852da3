"""The ROS 2 link (rclpy, from the PyPI wheels): the thesis's topics and the rover's hardware topics.

Callbacks arrive on the executor's thread; the link only hands them on (the runner queues them for
the node's own thread). Units change here and only here: the nodes work in inches and degrees, ROS
messages carry metres and radians (REP 103).
"""

from __future__ import annotations

import importlib
import json
import math
import threading
from collections.abc import Callable
from typing import Any

import numpy as np

from nlgraph.ros.topics import IN_TO_M, LOGICAL_QOS_DEPTH, json_default, message_type, publishers_of, range_limits

SONAR_FIELD_OF_VIEW = math.radians(15.0)  # the sim's cone (sensors.CONE_DEGREES)


def _missing(exc: ImportError) -> ImportError:
    return ImportError(f"ROS 2 is not installed ({exc.name}): pip install 'nlgraph[ros2]'")


class Ros2Link:
    """One rclpy node in its own context, spun by a background thread."""

    def __init__(self, name: str):
        try:
            import rclpy
            from rclpy.executors import SingleThreadedExecutor
            from rosgraph_msgs.msg import Clock
            from std_msgs.msg import String
        except ImportError as exc:
            raise _missing(exc) from None
        self._rclpy = rclpy
        self._String = String
        self._Clock = Clock
        self.context = rclpy.Context()
        rclpy.init(context=self.context, args=[])
        self.node = rclpy.create_node(name, context=self.context, start_parameter_services=False,
                                      enable_rosout=False)
        self._publishers: dict[str, Any] = {}
        # every publisher this node will use, made now: discovery runs while the nodes start, and
        # no first message (an `achieved`, a pan command) is lost to a publisher made late
        for topic in publishers_of(name):
            self._publisher(topic)
        self._executor = SingleThreadedExecutor(context=self.context)
        self._executor.add_node(self.node)
        self._thread = threading.Thread(target=self._spin, name=f"ros2-{name}", daemon=True)
        self._thread.start()

    def _spin(self) -> None:
        try:
            self._executor.spin()
        except Exception:  # the context was shut down under the executor
            return

    def close(self) -> None:
        try:
            self._executor.shutdown(timeout_sec=1.0)
            self.node.destroy_node()
            self._rclpy.shutdown(context=self.context)
        except Exception:
            pass  # already shut down (a signal's default handler)
        self._thread.join(timeout=2.0)

    def _publisher(self, topic: str):
        publisher = self._publishers.get(topic)
        if publisher is None:
            kind, depth = message_type(topic)
            publisher = self._publishers[topic] = self.node.create_publisher(_message_class(kind), topic, depth)
        return publisher

    # ---- the thesis's topics: the node messages as JSON text
    def publish_json(self, topic: str, message: dict) -> None:
        self._publisher(topic).publish(
            self._String(data=json.dumps(message, default=json_default)))

    def subscribe_json(self, topic: str, callback: Callable[[dict], None]) -> None:
        self.node.create_subscription(self._String, topic, lambda m: callback(json.loads(m.data)), LOGICAL_QOS_DEPTH)

    # ---- time
    def publish_clock(self, t: float) -> None:
        message = self._Clock()
        message.clock = _stamp(t)
        self._publisher("/clock").publish(message)

    def on_clock(self, callback: Callable[[float], None]) -> None:
        self.node.create_subscription(self._Clock, "/clock", lambda m: callback(m.clock.sec + m.clock.nanosec * 1e-9), 100)

    # ---- hardware, the node side
    def send_cmd_vel(self, speed_in: float, turn_rate: float) -> None:
        from geometry_msgs.msg import Twist

        message = Twist()
        message.linear.x = speed_in * IN_TO_M
        message.angular.z = turn_rate
        self._publisher("/cmd_vel").publish(message)

    def send_pan(self, t: float, pan_deg: float, tilt_deg: float) -> None:
        self._publisher("/pan_tilt/command").publish(_joints(t, pan_deg, tilt_deg))

    def on_imu(self, callback: Callable[[dict], None]) -> None:
        from sensor_msgs.msg import Imu

        def convert(m) -> None:
            q = m.orientation
            heading = math.degrees(math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z)))
            callback({"heading": heading, "yaw_rate": m.angular_velocity.z,
                      "accel_forward": m.linear_acceleration.x / IN_TO_M, "accel_left": m.linear_acceleration.y / IN_TO_M})
        self.node.create_subscription(Imu, "/imu/data", convert, 10)

    def on_odom(self, callback: Callable[[float], None]) -> None:
        from nav_msgs.msg import Odometry

        self.node.create_subscription(Odometry, "/odom", lambda m: callback(m.twist.twist.linear.x / IN_TO_M), 10)

    def on_range(self, callback: Callable[[str, float], None]) -> None:
        from sensor_msgs.msg import Range

        for name in ("front", "back", "pan"):
            self.node.create_subscription(Range, f"/ultrasonic/{name}",
                                          lambda m, name=name: callback(name, m.range / IN_TO_M), 10)

    def on_image(self, callback: Callable[[np.ndarray], None]) -> None:
        from sensor_msgs.msg import Image

        def convert(m) -> None:
            callback(np.frombuffer(m.data, np.uint8).reshape(m.height, m.width, 3))
        self.node.create_subscription(Image, "/camera/image_raw", convert, 2)

    # ---- hardware, the robot side (the sim node; a real rover's driver)
    def on_cmd_vel(self, callback: Callable[[float, float], None]) -> None:
        from geometry_msgs.msg import Twist

        self.node.create_subscription(Twist, "/cmd_vel", lambda m: callback(m.linear.x / IN_TO_M, m.angular.z), 10)

    def on_pan(self, callback: Callable[[float, float], None]) -> None:
        def convert(m) -> None:
            pan, tilt = (math.degrees(p) for p in m.position)
            callback(pan, tilt)
        self.node.create_subscription(_JointState(), "/pan_tilt/command", convert, 10)

    def publish_range(self, t: float, name: str, inches: float) -> None:
        from sensor_msgs.msg import Range

        low, high = range_limits()
        message = Range(radiation_type=Range.ULTRASOUND, field_of_view=SONAR_FIELD_OF_VIEW,
                        min_range=low, max_range=high, range=inches * IN_TO_M)
        message.header.stamp = _stamp(t)
        message.header.frame_id = f"sonar_{name}"
        self._publisher(f"/ultrasonic/{name}").publish(message)

    def publish_imu(self, t: float, imu: dict) -> None:
        from sensor_msgs.msg import Imu

        message = Imu()
        message.header.stamp = _stamp(t)
        message.header.frame_id = "base_link"
        half = math.radians(imu["heading"]) / 2
        message.orientation.z, message.orientation.w = math.sin(half), math.cos(half)
        message.angular_velocity.z = imu["yaw_rate"]
        message.linear_acceleration.x = imu["accel_forward"] * IN_TO_M
        message.linear_acceleration.y = imu["accel_left"] * IN_TO_M
        self._publisher("/imu/data").publish(message)

    def publish_odom(self, t: float, pose: tuple[float, float, float], encoder_speed: float, yaw_rate: float) -> None:
        from nav_msgs.msg import Odometry

        message = Odometry()
        message.header.stamp = _stamp(t)
        message.header.frame_id, message.child_frame_id = "odom", "base_link"
        x, y, heading = pose
        message.pose.pose.position.x, message.pose.pose.position.y = x * IN_TO_M, y * IN_TO_M
        half = math.radians(heading) / 2
        message.pose.pose.orientation.z, message.pose.pose.orientation.w = math.sin(half), math.cos(half)
        message.twist.twist.linear.x = encoder_speed * IN_TO_M
        message.twist.twist.angular.z = yaw_rate
        self._publisher("/odom").publish(message)

    def publish_joints(self, t: float, pan_deg: float, tilt_deg: float) -> None:
        self._publisher("/joint_states").publish(_joints(t, pan_deg, tilt_deg))

    def publish_image(self, t: float, frame: np.ndarray, jpeg: bytes | None) -> None:
        from sensor_msgs.msg import CompressedImage, Image

        message = Image(height=frame.shape[0], width=frame.shape[1], encoding="bgr8", step=frame.shape[1] * 3)
        message.header.stamp = _stamp(t)
        message.header.frame_id = "camera"
        message.data = frame.tobytes()
        self._publisher("/camera/image_raw").publish(message)
        if jpeg is not None:
            compressed = CompressedImage(format="jpeg")
            compressed.header = message.header
            compressed.data = jpeg
            self._publisher("/camera/image_raw/compressed").publish(compressed)

    # ---- what is on the graph (tests, docs)
    def topics(self) -> dict[str, list[str]]:
        return {name: types for name, types in self.node.get_topic_names_and_types()}


def _stamp(t: float):
    from builtin_interfaces.msg import Time

    sec = int(math.floor(t))
    return Time(sec=sec, nanosec=min(999_999_999, int(round((t - sec) * 1e9))))


def _message_class(kind: str):
    """`sensor_msgs/msg/Range` → the class."""
    package, _, name = kind.split("/")
    return getattr(importlib.import_module(f"{package}.msg"), name)


def _JointState():
    from sensor_msgs.msg import JointState

    return JointState


def _joints(t: float, pan_deg: float, tilt_deg: float):
    message = _JointState()(name=["pan", "tilt"], position=[math.radians(pan_deg), math.radians(tilt_deg)])
    message.header.stamp = _stamp(t)
    return message


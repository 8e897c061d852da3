"""What the nodes and the robot say to each other on real ROS: names, message types, units.

docs/ros.md shows these tables; a test holds the docs and a live graph to them.
"""

from __future__ import annotations

from nlgraph.sim.sensors import MAX_RANGE, MIN_RANGE

IN_TO_M = 0.0254
LOGICAL_QOS_DEPTH = 200  # the sim may run faster than real time: keep bursts, never drop a node message

# The thesis's topics (section 5.3), each carrying its node messages as JSON text in a
# std_msgs/String (the instruction dicts are JSON already). `heartbeat` is ours: the watchdog's.
LOGICAL_TOPICS = {
    "instruction": "the message broker's RUN instructions (and the stop after a timed move), to the arbiter",
    "status": "system stop (and the mission's outcome when it ends), from the broker",
    "sensors": "achieved / reading messages from movement, pan, timer, ultrasonic, ball tracking",
    "movement": "motion commands, arbiter to movement",
    "pan": "pan/tilt commands, arbiter to pan",
    "timer": "timer requests, arbiter to timer",
    "ultrasonic": "sensor requests, arbiter to ultrasonic",
    "heartbeat": "every node, 10 times a second: name, run id, incarnation (the watchdog's input)",
}

# The thesis's services; on ROS 2 each is a request and a reply topic (see docs/ros.md for why)
SERVICES = {
    "get_movement_data": "the movement node's motion, speed, speed setting, pose, odometer, held heading and angle left to turn",
    "set_movement_data": "set the movement node's speed setting, or tell it the wall a follow runs along",
    "get_ultrasonic_data": "the latest reading of one ultrasonic sensor (the pan sensor on request)",
}

# The hardware boundary: standard messages, REP 103 units. (publisher, subscribers)
HARDWARE_TOPICS = {
    "/cmd_vel": ("geometry_msgs/msg/Twist", "movement", "robot"),
    "/pan_tilt/command": ("sensor_msgs/msg/JointState", "pan", "robot"),
    "/ultrasonic/front": ("sensor_msgs/msg/Range", "robot", "ultrasonic"),
    "/ultrasonic/back": ("sensor_msgs/msg/Range", "robot", "ultrasonic"),
    "/ultrasonic/pan": ("sensor_msgs/msg/Range", "robot", "ultrasonic"),
    "/imu/data": ("sensor_msgs/msg/Imu", "robot", "movement"),
    "/odom": ("nav_msgs/msg/Odometry", "robot", "movement"),
    "/camera/image_raw": ("sensor_msgs/msg/Image", "robot", "ball_tracking"),
    "/camera/image_raw/compressed": ("sensor_msgs/msg/CompressedImage", "robot", "(viewers)"),
    "/joint_states": ("sensor_msgs/msg/JointState", "robot", "(viewers)"),
    "/clock": ("rosgraph_msgs/msg/Clock", "sim", "every node"),
}


# What each node publishes (thesis section 5.3, plus the heartbeat and the service halves)
NODE_PUBLISHES = {
    "message_broker": ("instruction", "status", "heartbeat", "get_movement_data/request",
                       "set_movement_data/request", "get_ultrasonic_data/request"),
    "arbiter": ("movement", "pan", "timer", "ultrasonic", "heartbeat"),
    "movement": ("sensors", "heartbeat", "get_movement_data/reply", "set_movement_data/reply", "/cmd_vel"),
    "pan": ("sensors", "heartbeat", "/pan_tilt/command"),
    "ultrasonic": ("sensors", "heartbeat", "get_ultrasonic_data/reply"),
    "timer": ("sensors", "heartbeat"),
    "ball_tracking": ("sensors", "heartbeat"),
    "sim": tuple(t for t, (_, publisher, _) in HARDWARE_TOPICS.items() if publisher in ("robot", "sim")),
}


def unmatched(beats, extra: dict[str, set[str]] | None = None) -> list[str]:
    """`node topic` for each publisher not yet connected to every subscriber the heartbeats (and
    `extra`: participant -> its subscriptions) announce: until there are none, a message could be
    lost to discovery."""
    subscriptions = {beat["node"]: set(beat.get("subscribes", ())) for beat in beats}
    subscriptions.update(extra or {})
    missing = []
    for beat in beats:
        for topic, connected in beat.get("matched", {}).items():
            wanted = sum(topic in topics for node, topics in subscriptions.items() if node != beat["node"])
            if connected < wanted:
                missing.append(f"{beat['node']} {topic}")
    return missing


def publishers_of(node: str) -> tuple[str, ...]:
    return NODE_PUBLISHES.get(node, ())


def message_type(topic: str) -> tuple[str, int]:
    """A topic's ROS message type and queue depth."""
    if topic in HARDWARE_TOPICS:
        kind = HARDWARE_TOPICS[topic][0]
        return kind, {"/clock": 100, "/camera/image_raw": 10, "/camera/image_raw/compressed": 2}.get(topic, 10)
    return "std_msgs/msg/String", LOGICAL_QOS_DEPTH


def all_topic_names() -> set[str]:
    """Every topic a run with every node and the sim puts on the graph (ROS names, leading slash)."""
    logical = {"/" + t for t in LOGICAL_TOPICS}
    services = {f"/{s}/{end}" for s in SERVICES for end in ("request", "reply")}
    return logical | services | set(HARDWARE_TOPICS)


def range_limits() -> tuple[float, float]:
    """The sonar's range in metres, as sensor_msgs/Range reports it."""
    return MIN_RANGE * IN_TO_M, MAX_RANGE * IN_TO_M


def json_default(value):
    """numpy numbers in node messages (the ball tracker's centroid) as plain JSON numbers."""
    item = getattr(value, "item", None)
    if item is None:
        raise TypeError(f"{type(value).__name__} is not JSON")
    return item()

"""The node runner's logic without middleware: a fake link that delivers at once, in this thread.
(tests/test_ros_middleware.py runs the same nodes on real ROS 2 and ROS 1, each in its own process.)"""

from collections import defaultdict

import pytest

from nlgraph.kinds import Outcome
from nlgraph.ros import runner as runner_module
from nlgraph.ros.runner import NODES, WATCHDOG, NodeRunner, QueuedPort, ServiceUnavailable
from nlgraph.ros.topics import NODE_PUBLISHES, all_topic_names, message_type, unmatched


class FakeLink:
    """Topics within one process: publish calls every subscriber at once."""

    def __init__(self):
        self.subscribed = set()
        self.subscribers = defaultdict(list)
        self.sent = []
        self.drive = []

    def publish_json(self, topic, message):
        self.sent.append((topic, message))
        for callback in list(self.subscribers[topic]):
            callback(message)

    def subscribe_json(self, topic, callback):
        self.subscribers[topic].append(callback)

    def matched(self):
        return {}

    def on_clock(self, callback):
        self.subscribers["/clock"].append(callback)

    def on_imu(self, callback):
        self.subscribers["/imu/data"].append(callback)

    def on_odom(self, callback):
        self.subscribers["/odom"].append(callback)

    def on_range(self, callback):
        self.subscribers["/ultrasonic"].append(callback)

    def on_image(self, callback):
        self.subscribers["/camera/image_raw"].append(callback)

    def send_cmd_vel(self, speed, rate):
        self.drive.append((speed, rate))

    def send_pan(self, t, pan, tilt):
        self.sent.append(("/pan_tilt/command", (pan, tilt)))

    def hardware(self, topic, *values):
        for callback in self.subscribers[topic]:
            callback(*values)


def drain(runner: NodeRunner, limit: int = 1000) -> None:
    """What the runner's loop does with each queued item."""
    for _ in range(limit):
        if runner.inbox.empty():
            return
        runner.handle(runner.inbox.get())
        runner._guarded(runner._periodic)


def beat(link, node, t=0.0, incarnation="a", ready=True):
    link.publish_json("heartbeat", {"node": node, "run": "r", "incarnation": incarnation, "t": t, "ready": ready,
                                    "heard": []})


def test_a_call_is_answered_by_the_server_of_its_service():
    link = FakeLink()
    server = NodeRunner("ultrasonic", link, "r")
    for name, inches in (("front", 12.5), ("back", 30.0), ("pan", 44.0)):
        link.hardware("/ultrasonic", name, inches)
    drain(server)
    server.node.ping()
    caller = QueuedPort(link, "message_broker", server.inbox, lambda: 0.0)

    def answer_now(message):  # the server's thread, here at once: drain its inbox
        drain(server)
    link.subscribe_json("get_ultrasonic_data/request", answer_now)
    assert caller.call("get_ultrasonic_data", {"param": "forward_distance"}) == 12.5
    assert caller.call("get_ultrasonic_data", {"param": "pan_distance"}) == 44.0


def test_an_unanswered_call_gives_up_within_its_timeout(monkeypatch):
    monkeypatch.setattr(runner_module, "SERVICE_RETRY", 0.001)
    link = FakeLink()
    clock = iter([0.0] + [0.1 * i for i in range(100)])
    port = QueuedPort(link, "message_broker", None, lambda: next(clock))
    with pytest.raises(ServiceUnavailable, match="get_movement_data"):
        port.call("get_movement_data", {})
    requests = [m for t, m in link.sent if t == "get_movement_data/request"]
    assert 4 <= len(requests) <= 7  # retried (a request lost to discovery), then gave up after 0.5 s


def test_the_broker_waits_for_every_node_then_stops_the_rover_when_one_falls_silent():
    link = FakeLink()
    instructions = [{"inst_count": 0, "inst_type": "run", "inst_next": -1, "inst_fail_next": -1, "tier": 0,
                     "parameters": {"timer": {"status": "active", "time": 30.0}}}]
    broker = NodeRunner("message_broker", link, "r", instructions)
    link.subscribe_json("get_movement_data/request", lambda request: link.publish_json(
        "get_movement_data/reply", {"caller": request["caller"], "id": request["id"],
                                    "reply": {"direction": None, "speed": 0.0, "speed_setting": 50.0}}))
    others = [n for n in NODES if n != "message_broker"]
    for n in others[:-1]:
        beat(link, n)
    link.hardware("/clock", 0.02)
    drain(broker)
    assert not broker.armed and broker.node.executed == 0  # ball_tracking not heard yet
    beat(link, others[-1])
    t = 0.02
    for _ in range(10):
        t += 0.02
        for n in others:
            beat(link, n, t)
        link.publish_json("sensors", {"sensor": "ultrasonic", "front": 100.0, "back": 100.0})
        link.hardware("/clock", t)
        drain(broker)
    assert broker.armed and broker.node.executed == 1 and broker.node.outcome is None
    for _ in range(int(WATCHDOG / 0.02) + 3):  # the timer node goes silent
        t += 0.02
        for n in others:
            if n != "timer":
                beat(link, n, t)
        link.publish_json("sensors", {"sensor": "ultrasonic", "front": 100.0, "back": 100.0})
        link.hardware("/clock", t)
        drain(broker)
    assert broker.node.outcome == Outcome.WATCHDOG_STOP
    status = [m for topic, m in link.sent if topic == "status"][-1]
    assert status["outcome"] == "watchdog_stop" and status["detail"] == {"lost": "timer (silent for 0.5 s)"}


def test_a_restarted_node_stops_the_mission():
    link = FakeLink()
    broker = NodeRunner("message_broker", link, "r", [])
    broker.armed = True
    beat(link, "pan", incarnation="first")
    drain(broker)
    beat(link, "pan", incarnation="second")
    drain(broker)
    assert broker.node.outcome == Outcome.WATCHDOG_STOP
    assert broker.node.events[-1].detail == {"lost": "pan (restarted)"}


def test_heartbeats_of_another_run_are_not_heard():
    link = FakeLink()
    broker = NodeRunner("message_broker", link, "r", [])
    link.publish_json("heartbeat", {"node": "pan", "run": "other", "incarnation": "x", "t": 0, "ready": True, "heard": []})
    drain(broker)
    assert "pan" not in broker.heard


def test_movement_waits_for_its_inputs_and_stops_without_the_broker():
    link = FakeLink()
    movement = NodeRunner("movement", link, "r")
    link.publish_json("movement", {"inst_count": 0, "direction": "forward"})
    drain(movement)
    assert movement.node.mode == "idle" and not movement.ready  # deferred: no IMU heading yet
    link.hardware("/imu/data", {"heading": 90.0, "yaw_rate": 0.0, "accel_forward": 0.0, "accel_left": 0.0})
    link.hardware("/odom", 0.0)
    beat(link, "message_broker")
    link.hardware("/clock", 0.02)
    drain(movement)
    assert movement.node.mode == "forward" and movement.node.reference == 90.0  # the deferred command ran
    assert link.drive[-1][0] > 0
    link.hardware("/clock", 0.02 + WATCHDOG + 0.1)  # the broker has not been heard since
    drain(movement)
    assert movement.node.mode == "idle" and link.drive[-1] == (0.0, 0.0)


def test_the_pan_head_sends_each_angle_to_the_robot():
    link = FakeLink()
    pan = NodeRunner("pan", link, "r")
    link.publish_json("pan", {"inst_count": 3, "direction": "left"})
    t = 0.0
    for _ in range(40):
        t += 0.02
        link.hardware("/clock", t)
        drain(pan)
    commands = [m for topic, m in link.sent if topic == "/pan_tilt/command"]
    assert commands[-1] == (90.0, 0.0) and len(commands) > 10  # a servo sweep, not a jump
    assert ("sensors", {"sensor": "pan", "inst_count": 3, "achieved": True}) in link.sent


def test_ultrasonic_pings_only_once_all_three_sensors_are_in():
    link = FakeLink()
    sonar = NodeRunner("ultrasonic", link, "r")
    link.hardware("/ultrasonic", "front", 20.0)
    link.hardware("/clock", 0.1)
    drain(sonar)
    assert not [m for topic, m in link.sent if topic == "sensors"]
    link.hardware("/ultrasonic", "back", 30.0)
    link.hardware("/ultrasonic", "pan", 40.0)
    link.hardware("/clock", 0.2)
    drain(sonar)
    assert ("sensors", {"sensor": "ultrasonic", "front": 20.0, "back": 30.0}) in link.sent


def test_an_unknown_node_is_refused():
    with pytest.raises(ValueError, match="unknown node"):
        NodeRunner("navigator", FakeLink())


def test_the_topic_table_names_a_type_for_every_topic_a_node_publishes():
    published = {t if t.startswith("/") else "/" + t for topics in NODE_PUBLISHES.values() for t in topics}
    assert published <= all_topic_names()
    assert message_type("sensors") == ("std_msgs/msg/String", 200)
    assert message_type("/ultrasonic/front")[0] == "sensor_msgs/msg/Range"


def test_publishers_count_as_connected_only_when_every_announced_subscriber_is():
    beats = [{"node": "arbiter", "subscribes": ["/instruction", "/status"], "matched": {"/timer": 0}},
             {"node": "timer", "subscribes": ["/timer"], "matched": {"/sensors": 1}},
             {"node": "message_broker", "subscribes": ["/sensors"], "matched": {"/instruction": 1}}]
    assert unmatched(beats) == ["arbiter /timer"]
    beats[0]["matched"]["/timer"] = 1
    assert unmatched(beats) == []
    assert unmatched(beats, {"sim": {"/sensors"}}) == ["timer /sensors"]  # the launcher listens too


def test_the_broker_stops_when_the_robots_clock_stands_still(monkeypatch):
    """Robot time stops with the sim, and every watchdog on it: the wall clock notices instead."""
    link = FakeLink()
    broker = NodeRunner("message_broker", link, "r", [])
    broker.exit_when_done = True
    link.hardware("/clock", 1.0)
    broker.clock_heard -= runner_module.CLOCK_STALL + 1  # the last /clock came long ago
    broker.run()  # returns: the mission is over
    assert broker.node.outcome == Outcome.WATCHDOG_STOP
    assert broker.node.events[-1].detail == {"lost": "the robot (no /clock for 2 s)"}


def test_the_stop_after_a_timed_move_takes_the_instructions_path():
    """Two publishers on one topic keep no order between them on real middleware: the stop that
    ends a timed move goes through the arbiter like the next instruction, so it cannot overtake it."""
    from nlgraph.compiler import compile_mission
    from nlgraph.sim.broker import MessageBroker
    from nlgraph.sim.bus import Bus
    from nlgraph.sim.nodes import Arbiter

    bus = Bus()
    sent = []
    for topic in ("instruction", "movement"):
        bus.port("probe").subscribe(topic, lambda m, topic=topic: sent.append((topic, m)))
    Arbiter(bus.port("arbiter"))
    broker = MessageBroker(bus.port("message_broker"), compile_mission("move forward for 2 seconds\nturn right\n").instructions, 40.0)
    broker.tick(0.0)
    bus.spin()
    broker.pending = {k: True for k in broker.pending}  # the timer ran out
    broker.tick(2.0)
    bus.spin()
    movement = [m for topic, m in sent if topic == "movement"]
    assert [m["direction"] for m in movement] == ["forward", "stop", "right"]  # in this order
    assert ("instruction", {"inst_count": 0, "movement": {"direction": "stop"}}) in sent


NODE_UNTIL_SIGTERM = """
import signal, sys
sys.path.insert(0, sys.argv[1])
from test_ros_runner import FakeLink
from nlgraph.ros.runner import NodeRunner
runner = NodeRunner("timer", FakeLink(), "r")
signal.signal(signal.SIGUSR1, lambda *_: None)  # a signal that only interrupts the node's waits
signal.signal(signal.SIGTERM, runner.stop)  # as `nlgraph node` does
print("up", flush=True)
runner.run()
"""


def test_a_node_leaves_on_sigterm_after_signals_interrupted_its_waits():
    """CPython 3.11's SimpleQueue.get(timeout=…), interrupted by a signal, can go on waiting with no
    timeout: on an inbox of that kind a node with nothing more arriving never looked at `stopping`
    again and had to be killed at shutdown (about once in 40 ROS 1 runs on a loaded machine). Here
    1,500 interrupted waits come before the SIGTERM; on a SimpleQueue the hang came within ~1,000."""
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    node = subprocess.Popen([sys.executable, "-c", NODE_UNTIL_SIGTERM, str(Path(__file__).parent)],
                            stdout=subprocess.PIPE, text=True)
    try:
        assert node.stdout.readline() == "up\n"
        for _ in range(1500):
            os.kill(node.pid, signal.SIGUSR1)
            time.sleep(0.002)
        node.send_signal(signal.SIGTERM)
        assert node.wait(timeout=10) == 0
    finally:
        node.kill()
        node.wait()


NODE_WITH_A_CLOSE_THAT_HANGS = """
import sys, threading
sys.path.insert(0, sys.argv[1])
import nlgraph.ros
from test_ros_runner import FakeLink

class Hanging(FakeLink):
    def publish_json(self, topic, message):  # the run loop's first heartbeat: the signal handlers are set
        if not self.sent:
            print("up", flush=True)
        super().publish_json(topic, message)

    def close(self):  # as rclpy's destroy or shutdown waiting on the executor's thread for good
        threading.Event().wait()

def open_link(transport, name):
    return Hanging()

nlgraph.ros.open_link = open_link
from nlgraph.ros.runner import main
main(["timer", "--transport", "ros2"])
"""


def test_a_node_told_to_stop_leaves_though_its_links_close_hangs():
    """Once in a CI run the pan node was still there 10 s after SIGTERM and the launcher had to kill
    it: rclpy's close can wait for good. Told to stop, a node leaves within LEAVE_GRACE whatever the
    close does."""
    import signal
    import subprocess
    import sys
    from pathlib import Path

    from nlgraph.ros.runner import LEAVE_GRACE

    node = subprocess.Popen([sys.executable, "-c", NODE_WITH_A_CLOSE_THAT_HANGS, str(Path(__file__).parent)],
                            stdout=subprocess.PIPE, text=True)
    try:
        assert node.stdout.readline() == "up\n"
        node.send_signal(signal.SIGTERM)
        assert node.wait(timeout=LEAVE_GRACE + 10) == 0
    finally:
        node.kill()
        node.wait()

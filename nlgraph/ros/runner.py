"""One of the thesis's nodes on real middleware: the same node classes as in the sim, a Port over
the link, drivers that read and command the robot over its standard topics, and a watchdog.

Middleware callbacks arrive on the link's thread; they are only queued there. The node's own
thread drains the queue, so node code stays single-threaded exactly as on the in-process bus.
Time is the robot's: `/clock` when the robot is the sim, the wall clock on a real rover.
"""

from __future__ import annotations

import itertools
import math
import os
import queue
import sys
import threading
import time
import uuid
from collections.abc import Callable, Sequence
from typing import Any

from nlgraph.instruction import InstructionLike
from nlgraph.kinds import NODES
from nlgraph.ros.topics import SERVICES, unmatched
from nlgraph.ros.simnode import NODE_LEAD
from nlgraph.sim.broker import SENSOR_LATENCY, MessageBroker
from nlgraph.sim.loop import CONTROL_EVERY, DT, PING_EVERY
from nlgraph.sim.nodes import Arbiter, BallTracking, Movement, Pan, Timer, Ultrasonic
from nlgraph.sim.physics import RoverSpec

CONTROL_PERIOD = CONTROL_EVERY * DT
PING_PERIOD = PING_EVERY * DT
HEARTBEAT_PERIOD = 0.1  # seconds of robot time between heartbeats
WATCHDOG = 0.5  # seconds of silence (a node's heartbeat, the sonar data) before the rover is stopped
SERVICE_TIMEOUT = 0.5  # seconds of robot time a service call waits for its reply (retrying)
SERVICE_WALL_LIMIT = 2.0  # wall seconds, whatever the robot's clock does
SERVICE_RETRY = 0.05
CLOCK_STALL = 2.0  # wall seconds without /clock, once it ran, before the robot counts as gone
# wall seconds a node told to stop has to close its link before it exits as it is: above the link's
# own bounded close (executor 1 s + spin thread 2 s), under the launcher's SIGKILL grace (launch.py)
LEAVE_GRACE = 5.0
SERVICE_OWNER = {"get_movement_data": "movement", "set_movement_data": "movement", "get_ultrasonic_data": "ultrasonic"}
_CLOCK = object()  # an inbox item: the robot's time moved on


class ServiceUnavailable(RuntimeError):
    def __init__(self, service: str):
        super().__init__(f"no reply from the `{service}` service within {SERVICE_TIMEOUT:g} s")
        self.service = service


class QueuedPort:
    """The Port the nodes know (publish, subscribe, advertise, call) over a middleware link.
    Subscriptions and service requests are queued for the node's thread; a call waits on the
    caller's thread for its reply, which the link's thread delivers directly."""

    def __init__(self, link, node: str, inbox: queue.Queue, clock: Callable[[], float]):
        self.link = link
        self.clock = clock  # the robot's latest time, as the link's thread hears it
        self.node = node
        self.inbox = inbox
        self._ids = itertools.count()
        self._waiting: dict[int, list] = {}
        self._replies: set[str] = set()

    def publish(self, topic: str, message: dict) -> None:
        self.link.publish_json(topic, message)

    def subscribe(self, topic: str, callback: Callable[[dict], None]) -> None:
        if topic == "/camera1/image_raw":  # the camera is hardware: a sensor_msgs/Image
            self.link.on_image(lambda frame: self.inbox.put((callback, {"frame": frame})))
        else:
            self.link.subscribe_json(topic, lambda message: self.inbox.put((callback, message)))

    def advertise(self, service: str, handler: Callable[[dict], Any]) -> None:
        def answer(request: dict) -> None:
            self.link.publish_json(f"{service}/reply", {"caller": request["caller"], "id": request["id"],
                                                        "reply": handler(request["request"])})
        self.link.subscribe_json(f"{service}/request", lambda request: self.inbox.put((answer, request)))

    def expect_replies(self, services: Sequence[str]) -> None:
        """Subscribe to the replies before the first call, so discovery is not on the first call's clock."""
        for service in services:
            if service not in self._replies:
                self._replies.add(service)
                self.link.subscribe_json(f"{service}/reply", self._on_reply)

    def _on_reply(self, message: dict) -> None:
        waiting = self._waiting.get(message["id"]) if message.get("caller") == self.node else None
        if waiting is not None:
            waiting[1] = message["reply"]
            waiting[0].set()

    def call(self, service: str, request: dict) -> Any:
        self.expect_replies([service])
        call_id = next(self._ids)
        waiting: list = [threading.Event(), None]
        self._waiting[call_id] = waiting
        deadline, wall_deadline = self.clock() + SERVICE_TIMEOUT, time.monotonic() + SERVICE_WALL_LIMIT
        try:
            while True:  # a request lost before discovery finished is sent again
                self.link.publish_json(f"{service}/request", {"caller": self.node, "id": call_id, "request": request})
                if waiting[0].wait(SERVICE_RETRY):
                    return waiting[1]
                if self.clock() > deadline or time.monotonic() > wall_deadline:
                    raise ServiceUnavailable(service)
        finally:
            del self._waiting[call_id]


class DriveLink:
    """The movement node's drive and IMU over the robot's topics (/imu/data, /odom, /cmd_vel)."""

    def __init__(self, link, inbox: queue.Queue):
        self.link = link
        self._imu: dict | None = None
        self._speed: float | None = None
        link.on_imu(lambda reading: inbox.put((self._set_imu, reading)))
        link.on_odom(lambda speed: inbox.put((self._set_speed, speed)))

    @property
    def setters(self) -> list:
        return [self._set_imu, self._set_speed]

    def _set_imu(self, reading: dict) -> None:
        self._imu = reading

    def _set_speed(self, speed: float) -> None:
        self._speed = speed

    @property
    def ready(self) -> bool:
        return self._imu is not None and self._speed is not None

    def imu(self) -> dict:
        assert self._imu is not None, "the movement node starts once the IMU has been heard"
        return self._imu

    def command(self, speed: float, turn_rate: float) -> None:
        self.link.send_cmd_vel(speed, turn_rate)

    def forward_velocity(self) -> float:
        return self._speed or 0.0

    def odometry(self, dt: float) -> float:
        return abs(self._speed or 0.0) * dt


class HeadLink:
    """The pan/tilt head: the pan node's servo loop sets its angle, each change goes to the robot."""

    def __init__(self, link, clock: Callable[[], float]):
        self.link = link
        self.clock = clock
        self._angle = 0.0
        self._tilt = 0.0

    @property
    def angle(self) -> float:
        return self._angle

    @angle.setter
    def angle(self, value: float) -> None:
        self._angle = value
        self.link.send_pan(self.clock(), self._angle, self._tilt)

    @property
    def tilt(self) -> float:
        return self._tilt

    @tilt.setter
    def tilt(self, value: float) -> None:
        self._tilt = value
        self.link.send_pan(self.clock(), self._angle, self._tilt)


class SonarLink:
    """The three ultrasonic sensors' latest readings (sensor_msgs/Range), for the ultrasonic node."""

    def __init__(self, link, inbox: queue.Queue):
        self.readings: dict[str, float] = {}
        link.on_range(lambda name, inches: inbox.put((self._set, (name, inches))))

    @property
    def setters(self) -> list:
        return [self._set]

    def _set(self, reading: tuple[str, float]) -> None:
        self.readings[reading[0]] = reading[1]

    @property
    def ready(self) -> bool:
        return len(self.readings) == 3

    def ping_all(self) -> dict[str, float]:
        return dict(self.readings)


class NodeRunner:
    """Runs one node: builds it on a QueuedPort, drains its inbox, does its periodic work on the
    robot's clock, sends heartbeats, and keeps the watchdogs (the broker watches every node and the
    sonar data; movement watches the broker)."""

    def __init__(self, name: str, link, run_id: str = "", instructions: Sequence[InstructionLike] = (),
                 sim_time: bool = True, spec: RoverSpec | None = None):
        if name not in NODES:
            raise ValueError(f"unknown node {name!r}: one of {', '.join(NODES)}")
        self.name = name
        self.link = link
        self.run_id = run_id
        self.incarnation = uuid.uuid4().hex[:8]
        # not a SimpleQueue: its get(timeout=…), interrupted by a signal, can go on waiting with no
        # timeout (CPython 3.11), and then a node with nothing more arriving never left on SIGTERM
        self.inbox: queue.Queue = queue.Queue()
        self.sim_time = sim_time
        self._start = time.monotonic()
        self.latest_clock = 0.0  # written by the link's thread: a service call's deadline reads it
        self.clock_heard = math.inf  # wall time /clock was last heard
        self.port = QueuedPort(link, name, self.inbox, self._robot_time)
        self.stopping = threading.Event()
        self.now = 0.0
        self.started = False  # the robot's clock has moved
        self.heard: dict[str, tuple[str, float, bool]] = {}  # node -> (incarnation, robot time last heard, ready)
        self.armed = False  # the broker: every node has been heard, ready
        self.report: Callable | None = None  # the broker alone: told each new event (instruction start, stop…)
        self._reported = 0
        self.beats: dict[str, dict] = {}  # node -> its last heartbeat
        self.exit_when_done = False
        self.deferred: list[tuple[Any, Any]] = []
        self._last: dict[str, float] = {}
        self.sensors_heard = 0.0
        spec = spec or RoverSpec()
        self.node: Any
        self.inputs: list = []
        link.subscribe_json("heartbeat", lambda beat: self.inbox.put((self._on_heartbeat, beat)))
        if sim_time:
            link.on_clock(self._on_clock)
        if name == "message_broker":
            # the robot's clock lets a node run up to NODE_LEAD behind it: the broker hears, and is
            # obeyed, that much later than on the in-process bus, so it brakes that much sooner
            self.node = MessageBroker(self.port, instructions, spec.acceleration, latency=SENSOR_LATENCY + NODE_LEAD)
            self.port.expect_replies(list(SERVICES))
            link.subscribe_json("sensors", lambda m: self.inbox.put((self._on_sensors, m)))
        elif name == "arbiter":
            self.node = Arbiter(self.port)
        elif name == "movement":
            drive = DriveLink(link, self.inbox)
            self.inputs.append(drive)
            self.node = Movement(self.port, drive, spec)
        elif name == "pan":
            self.node = Pan(self.port, HeadLink(link, lambda: self.now))
        elif name == "ultrasonic":
            sonar = SonarLink(link, self.inbox)
            self.inputs.append(sonar)
            self.node = Ultrasonic(self.port, sonar)
        elif name == "timer":
            self.node = Timer(self.port)
        else:
            self.node = BallTracking(self.port)

    def _on_clock(self, t: float) -> None:  # the link's thread
        self.latest_clock = t
        self.clock_heard = time.monotonic()
        self.inbox.put((_CLOCK, t))

    def _robot_time(self) -> float:
        return self.latest_clock if self.sim_time else time.monotonic() - self._start

    @property
    def ready(self) -> bool:
        return all(i.ready for i in self.inputs)

    @property
    def input_setters(self) -> list:
        return [setter for i in self.inputs for setter in i.setters]

    def _on_heartbeat(self, beat: dict) -> None:
        if beat.get("run") != self.run_id or beat.get("node") == self.name:
            return
        node = beat["node"]
        previous = self.heard.get(node)
        self.heard[node] = (beat["incarnation"], self.now, bool(beat.get("ready")))
        self.beats[node] = beat
        if self.name == "message_broker" and previous is not None and previous[0] != beat["incarnation"] and self.armed:
            self.node.lost(f"{node} (restarted)")  # its state is gone: never carry on with a fresh node

    def _on_sensors(self, message: dict) -> None:
        if message.get("sensor") == "ultrasonic":
            self.sensors_heard = self.now

    def _heartbeat(self) -> None:
        beat: dict = {"node": self.name, "run": self.run_id, "incarnation": self.incarnation, "t": self.now,
                      "ready": self.ready, "heard": sorted(n for n in self.heard if n in NODES),
                      "subscribes": sorted(self.link.subscribed), "matched": self.link.matched()}
        if self.name == "message_broker":
            beat.update(pc=self.node.pc, executed=self.node.executed)
        self.link.publish_json("heartbeat", beat)

    def _due(self, task: str, period: float) -> float | None:
        """The time since this task last ran when it is due again, else None."""
        last = self._last.get(task)
        if last is not None and self.now < last + period - 1e-9:
            return None
        self._last[task] = self.now
        return self.now - last if last is not None else period

    def _periodic(self) -> None:
        if not self.started:
            return
        if self._due("heartbeat", HEARTBEAT_PERIOD) is not None:
            self._heartbeat()
        if not self.ready:
            return
        dt = self._due("control", PING_PERIOD if self.name == "ultrasonic" else CONTROL_PERIOD)
        if dt is None:
            return
        if self.name == "message_broker":
            if not self.armed:  # the mission starts once every node is up, has its inputs and is connected
                own = {"node": self.name, "subscribes": sorted(self.link.subscribed), "matched": self.link.matched()}
                # and each was heard lately: a node whose beats stopped after its first would be "lost"
                # by the watchdog at the mission's first tick
                self.armed = all(n in self.heard and self.heard[n][2] and self.now - self.heard[n][1] <= WATCHDOG / 2
                                 for n in NODES if n != self.name) and not unmatched([*self.beats.values(), own])
                self.sensors_heard = self.now
                return
            self._watch()
            self.node.tick(self.now)
            if self.report is not None:
                for event in self.node.events[self._reported:]:
                    self.report(event)
                self._reported = len(self.node.events)
            if self.exit_when_done and self.node.outcome is not None:
                self.stopping.set()
        elif self.name == "movement":
            broker = self.heard.get("message_broker")
            if broker is None or self.now - broker[1] > WATCHDOG:
                if self.node.mode != "idle":
                    self.node.on_movement({"inst_count": -1, "direction": "stop"})  # never drive on without the broker
                self.node.mode = "idle"
                self.node.drive.command(0.0, 0.0)
            else:
                self.node.update(dt)
        elif self.name == "pan":
            self.node.update(dt)
        elif self.name == "ultrasonic":
            self.node.ping()
        elif self.name == "timer":
            self.node.update(self.now)

    def _watch(self) -> None:
        """The broker's watchdog: every node's heartbeat and the sonar data, at most WATCHDOG old."""
        for node in NODES:
            if node == self.name:
                continue
            heard = self.heard.get(node)
            if heard is None or self.now - heard[1] > WATCHDOG:
                self.node.lost(f"{node} (silent for {WATCHDOG:g} s)")
                return
        if self.now - self.sensors_heard > WATCHDOG:
            self.node.lost(f"ultrasonic data (none for {WATCHDOG:g} s)")

    def _guarded(self, work: Callable, *arguments) -> None:
        """Do `work`; a service left unanswered is, for the broker, a node lost (the others raise)."""
        try:
            work(*arguments)
        except ServiceUnavailable as missing:
            if self.name != "message_broker":
                raise
            self.node.lost(f"{SERVICE_OWNER[missing.service]} (no reply from {missing.service})")

    def handle(self, item: tuple[Any, Any]) -> None:
        """One inbox item, on the node's thread. Node messages wait until the robot's inputs are in
        (movement needs the IMU's heading before its first command)."""
        callback, argument = item
        if callback is _CLOCK:
            self.now = max(self.now, argument)
            self.started = True
        elif self.name == "message_broker" and not self.armed and callback != self._on_heartbeat:
            return  # before the mission starts the broker listens only for the nodes (fresh readings follow)
        elif not self.ready and callback not in self.input_setters:
            self.deferred.append(item)
        else:
            self._guarded(callback, argument)
            while self.deferred and self.ready:
                self._guarded(*self.deferred.pop(0))

    def stop(self, *_signal) -> None:
        """Leave the run loop within one inbox wait (a SIGTERM or SIGINT handler)."""
        self.stopping.set()

    def run(self) -> None:
        parent = os.getppid()
        last_beat = -math.inf
        while not self.stopping.is_set():
            try:
                self.handle(self.inbox.get(timeout=0.02))
            except queue.Empty:
                if os.getppid() != parent:
                    return  # the launcher is gone: nobody will stop this node
            if not self.sim_time:
                self.now = self._robot_time()
                self.started = True
            if self.sim_time and self.name == "message_broker" and time.monotonic() - self.clock_heard > CLOCK_STALL:
                # robot time stands still when the sim is gone, and every watchdog with it
                self.node.lost(f"the robot (no /clock for {CLOCK_STALL:g} s)")
                if self.exit_when_done:
                    self.stopping.set()
            if not self.started and time.monotonic() - last_beat >= HEARTBEAT_PERIOD:
                last_beat = time.monotonic()  # before the clock starts: heartbeats on the wall clock
                self._heartbeat()
            self._guarded(self._periodic)


def _leave_now() -> None:
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def main(argv: Sequence[str] | None = None) -> int:
    """`python -m nlgraph.ros.runner NAME --transport ros2 …`: what `nlgraph node` and the launcher start."""
    import argparse
    import json
    import signal

    from nlgraph.ros import TRANSPORTS, open_link

    parser = argparse.ArgumentParser(prog="nlgraph node")
    parser.add_argument("name", choices=NODES)
    parser.add_argument("--transport", choices=list(TRANSPORTS), default="ros2")
    parser.add_argument("--instructions", help="the broker's instruction array (JSON file)")
    parser.add_argument("--run-id", default="")
    parser.add_argument("--wall-time", action="store_true", help="the robot's time is the wall clock (no /clock)")
    args = parser.parse_args(argv)
    instructions = []
    if args.instructions:
        with open(args.instructions, encoding="utf-8") as stream:
            instructions = json.load(stream)
    link = open_link(args.transport, args.name)
    runner = NodeRunner(args.name, link, args.run_id, instructions, sim_time=not args.wall_time)

    def leave(*_signal) -> None:
        """Stop, and leave within LEAVE_GRACE whatever the link's close does: rclpy's destroy and
        shutdown can wait on the executor's thread for good (once in a CI run the pan node was
        still there 10 s after SIGTERM, and the launcher killed it)."""
        runner.stop()
        deadline = threading.Timer(LEAVE_GRACE, _leave_now)
        deadline.daemon = True
        deadline.start()

    signal.signal(signal.SIGTERM, leave)
    signal.signal(signal.SIGINT, leave)
    try:
        runner.run()
    finally:
        link.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""`nlgraph run --ros2`: the thesis's seven nodes, each in its own process, and the sim as the robot
in this one; run the mission, sum it up as the in-process run does, and shut everything down.

The launcher is also the referee: it owns the physics, so it counts contacts, the goal and the
path; the broker tells it how the program ended (its `status` message), the ball tracker whether
the ball was seen.
"""

from __future__ import annotations

import fcntl
import json
import math
import os
import pickle
import queue
import random
import shutil
import socket
import signal
import subprocess
import sys
import tempfile
import threading
import time
import uuid
import xmlrpc.client
from collections.abc import Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import IO

from nlgraph.instruction import InstructionLike
from nlgraph.kinds import NODES, Outcome
from nlgraph.ros.runner import CONTROL_PERIOD, SERVICE_TIMEOUT, WATCHDOG
from nlgraph.ros.topics import all_topic_names, unmatched
from nlgraph.sim.loop import CONTROL_EVERY, SETTLE_TIME, summarize
from nlgraph.sim.world import World, time_allowed

DOMAINS = 101  # ROS 2 domain ids 1..101 (each uses its own UDP ports)
START_TIMEOUT = 60.0  # wall seconds for every node to start, hear the others and get its inputs
# wall seconds a node has to exit after SIGTERM before it is killed: well above a ROS 2 node's own
# bounded close (executor 1 s + spin thread 2 s), so only a hung node is killed, even on a loaded machine
STOP_GRACE = 10.0
STATUS_GRACE = 2.0  # wall seconds for the recorder to write the last status the launcher heard
PAUSE = 0.4  # wall seconds a `pause` fault stops a node for: under NODE_SILENT (simnode.py), so the clock waits for it


class LaunchError(RuntimeError):
    """The nodes could not be started (the message says which and shows its last lines)."""


@dataclass(frozen=True, slots=True)
class Fault:
    """At `time` seconds of the run: `kill` a node, `restart` it (kill, then start it again), or
    `pause` it for PAUSE wall seconds (SIGSTOP, then SIGCONT: a node starved on a loaded machine)."""

    time: float
    action: str
    node: str


@dataclass
class RosRun:
    summary: dict
    stopped_after_fault_s: float | None = None  # robot time from the first fault to the rover at rest
    drive_commands_after_restart: int = 0
    killed_at_shutdown: tuple[str, ...] = ()  # nodes that ignored SIGTERM for STOP_GRACE and were killed
    topics: dict[str, list[str]] = field(default_factory=dict)
    path: list[tuple[float, float]] = field(default_factory=list)


LOOPBACK_PROFILE = Path(__file__).with_name("fastdds_loopback.xml")


def ros_environment() -> None:
    """The loopback interface only, unless the user chose otherwise (a sim needs no network):
    Fast DDS over UDP on 127.0.0.1 (fastdds_loopback.xml says why not ROS's LOCALHOST range,
    which adds shared memory)."""
    if "FASTDDS_DEFAULT_PROFILES_FILE" in os.environ or "ROS_AUTOMATIC_DISCOVERY_RANGE" in os.environ:
        os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        return
    os.environ["FASTDDS_DEFAULT_PROFILES_FILE"] = str(LOOPBACK_PROFILE)
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "SYSTEM_DEFAULT"  # the profile decides


def claim_domain():
    """A ROS 2 domain for one run: ROS_DOMAIN_ID when the user set it, else the first domain from a
    random start that no other nlgraph run on this machine holds (a lock file held for the run), so
    two runs never hear each other. Returns (domain, the lock to keep open)."""
    if os.environ.get("ROS_DOMAIN_ID"):
        return int(os.environ["ROS_DOMAIN_ID"]), None
    start = random.SystemRandom().randrange(DOMAINS)
    for offset in range(DOMAINS):
        domain = (start + offset) % DOMAINS + 1
        lock = open(Path(tempfile.gettempdir()) / f"nlgraph-ros-domain-{domain}.lock", "w")
        try:
            fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            lock.close()
            continue
        return domain, lock
    raise LaunchError(f"all {DOMAINS} ROS domains are taken by other nlgraph runs; set ROS_DOMAIN_ID")


class Launcher:
    def __init__(self, instructions: Sequence[InstructionLike], world: World, seed: int = 0,
                 transport: str = "ros2", rate: float = 1.0, record: str | None = None):
        from nlgraph.ros import open_link
        from nlgraph.ros.simnode import Heartbeats, SimRobot

        ros_environment()
        # ROS 2 runs are kept apart by their domain, ROS 1 runs by their own master (ros1_master)
        self.domain: int | None
        self._domain_lock: IO | None
        self.domain, self._domain_lock = claim_domain() if transport == "ros2" else (None, None)
        self.transport = transport
        self.rate = rate
        self.run_id = uuid.uuid4().hex[:8]
        self.world = world
        self.seed = seed
        self.folder = Path(tempfile.mkdtemp(prefix="nlgraph-ros-"))
        self.instructions_file = self.folder / "instructions.json"
        self.instructions_file.write_text(json.dumps(list(instructions)), encoding="utf-8")
        self.processes: dict[str, subprocess.Popen] = {}
        self.link = open_link(transport, "sim", self.domain)
        self.robot = SimRobot(world, self.link, seed)
        self.events: queue.SimpleQueue = queue.SimpleQueue()
        self.heartbeats = Heartbeats(NODES, self.run_id)
        self.ball_seen = False
        self.ball_seen_now = False
        self.link.subscribe_json("heartbeat", lambda beat: self.events.put(("heartbeat", beat)))
        self.link.subscribe_json("status", lambda status: self.events.put(("status", status)))
        self.link.subscribe_json("sensors", self._on_sensors)
        self.recorder = None
        if record is not None:
            from nlgraph.ros.bag import Ros1Recorder, Ros2Recorder

            self.recorder = Ros1Recorder(record) if transport == "ros1" else \
                Ros2Recorder(self.link, record, lambda: self.robot.now)

    def _on_sensors(self, message: dict) -> None:
        if message.get("sensor") == "ball":
            self.ball_seen_now = bool(message["seen"])
            self.ball_seen |= self.ball_seen_now

    # ---- the node processes
    def spawn(self, name: str) -> None:
        command = [sys.executable, "-m", "nlgraph.ros.runner", name, "--transport", self.transport,
                   "--run-id", self.run_id]
        if name == "message_broker":
            command += ["--instructions", str(self.instructions_file)]
        environment = dict(os.environ)
        if self.domain is not None:
            environment["ROS_DOMAIN_ID"] = str(self.domain)
        with open(self.folder / f"{name}.log", "ab") as log:  # what the node prints, shown if it fails to start
            self.processes[name] = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log, stderr=log,
                                                    env=environment)

    def kill(self, name: str) -> None:
        process = self.processes[name]
        process.kill()
        process.wait()

    def pause(self, name: str) -> None:
        """Stop the node's process for PAUSE wall seconds (a timer thread lets it go on)."""
        process = self.processes[name]
        process.send_signal(signal.SIGSTOP)

        def go_on() -> None:
            if process.poll() is None:
                process.send_signal(signal.SIGCONT)

        resume = threading.Timer(PAUSE, go_on)
        resume.daemon = True
        resume.start()

    def _tail(self, name: str) -> str:
        lines = (self.folder / f"{name}.log").read_text(errors="replace").strip().splitlines()
        return "\n".join("    " + line for line in lines[-8:]) or "    (nothing printed)"

    def _drain(self) -> list[dict]:
        statuses: list[dict] = []
        while True:
            try:
                kind, message = self.events.get_nowait()
            except queue.Empty:
                return statuses
            if kind == "heartbeat":
                self.heartbeats.heard(message, self.robot.now)
            elif kind == "status" and "outcome" in message:
                statuses.append(message)

    def start(self, nodes: Sequence[str] = NODES) -> None:
        """Start the nodes; return once each is up, hears every other and has its robot inputs (the
        robot publishes its state at time 0 meanwhile), so no message of the run is lost to discovery."""
        for name in nodes:
            self.spawn(name)
        deadline = time.monotonic() + START_TIMEOUT
        others = set(nodes)
        while True:
            self.robot.publish_state(clock=False)
            time.sleep(0.1)
            self._drain()
            for name, process in self.processes.items():
                if process.poll() is not None:
                    raise LaunchError(f"the {name} node exited at start-up (code {process.returncode}):\n{self._tail(name)}")
            ready = [n for n in nodes if self.heartbeats.latest.get(n, {}).get("ready")
                     and set(self.heartbeats.latest[n]["heard"]) >= others - {n}]
            beats = [self.heartbeats.latest[n] for n in ready]
            if len(ready) == len(nodes) and not unmatched(beats, self._listeners()):
                return
            if time.monotonic() > deadline:
                missing = ", ".join([n for n in nodes if n not in ready] + unmatched(beats, self._listeners()))
                raise LaunchError(f"not ready within {START_TIMEOUT:g} s (not up, or not connected yet): {missing}")

    def _listeners(self) -> dict[str, set[str]]:
        """What this process (and on ROS 1 `rosbag record`) subscribes to: the nodes' publishers must
        reach it too. (ROS 2's recorder subscribes through this process's own link.)"""
        listeners = {"sim": set(self.link.subscribed)}
        if self.recorder is not None and self.transport == "ros1":
            listeners["recorder"] = all_topic_names()
        return listeners

    def stop(self) -> tuple[str, ...]:
        """SIGTERM every node, SIGKILL what is left after STOP_GRACE; the nodes that had to be killed."""
        began = time.monotonic()
        killed = []
        if self.recorder is not None:
            self.recorder.close()  # before the nodes go: the recording ends with the run
            self.recorder = None
        for process in self.processes.values():
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
        for name, process in self.processes.items():
            try:
                process.wait(timeout=max(0.0, began + STOP_GRACE - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
                killed.append(name)
        self.link.close()
        if self._domain_lock is not None:
            self._domain_lock.close()
            self._domain_lock = None
        shutil.rmtree(self.folder, ignore_errors=True)
        return tuple(killed)

    # ---- the run
    def run(self, max_time: float, faults: Sequence[Fault] = ()) -> RosRun:
        from nlgraph.ros.simnode import Pace

        robot = self.robot
        pending = sorted(faults, key=lambda f: f.time)
        final: dict | None = None
        settle_until = math.inf
        first_fault: float | None = None
        stopped_after: float | None = None
        restarted_at: float | None = None
        drive_after_restart = 0
        began = time.monotonic()
        pace = Pace(self.rate, robot.now)
        while robot.now < max_time:
            robot.step()
            if robot.physics.contacts:
                break
            if robot.step_count % CONTROL_EVERY:
                continue  # the rest at the control rate
            while pending and robot.now >= pending[0].time:
                fault = pending.pop(0)
                if fault.action == "pause":
                    self.pause(fault.node)
                    continue
                first_fault = robot.now if first_fault is None else first_fault
                self.kill(fault.node)
                if fault.action == "restart":
                    self.spawn(fault.node)
                    restarted_at = robot.now
            if restarted_at is not None and robot.last_drive_command > restarted_at + CONTROL_PERIOD:
                drive_after_restart += 1
                restarted_at = robot.last_drive_command
            if first_fault is not None and stopped_after is None and robot.at_rest:
                stopped_after = robot.now - first_fault
            statuses = self._drain()
            self.heartbeats.hold(robot.now, lambda: statuses.extend(self._drain()))
            for status in statuses:
                final = final or status
                settle_until = min(settle_until, robot.now + SETTLE_TIME)
            broker = self.heartbeats.latest.get("message_broker")
            if final is None and broker is not None and robot.now - broker["heard_at"] > 2 * WATCHDOG + SERVICE_TIMEOUT:
                final = {"outcome": str(Outcome.WATCHDOG_STOP), "inst": broker.get("pc", -1), "t": robot.now,
                         "detail": {"lost": "message_broker"}, "executed": broker.get("executed", 0), "safety_stops": 0}
                settle_until = robot.now + SETTLE_TIME
            if final is not None and (robot.at_rest or robot.now >= settle_until):
                break
            pace.wait(robot.now)
        if final is not None and self.recorder is not None and self.transport == "ros2":
            from nlgraph.ros.bag import Ros2Recorder

            assert isinstance(self.recorder, Ros2Recorder)
            self.recorder.wait_for("/status", STATUS_GRACE)  # the recording holds how the run ended
        topics = self.link.topics()
        summary = self.summary(final, robot.now, time.monotonic() - began)
        return RosRun(summary, stopped_after, drive_after_restart, self.stop(), topics, robot.path)

    def summary(self, final: dict | None, sim_time: float, wall: float) -> dict:
        robot, world = self.robot, self.world
        if robot.physics.contacts:
            outcome = Outcome.COLLISION
        elif final is None:
            outcome = Outcome.TIMEOUT
        else:
            outcome = Outcome(final["outcome"])
        broker = self.heartbeats.latest.get("message_broker", {})
        summary = summarize(outcome, world, self.seed, sim_time,
                            final["executed"] if final else broker.get("executed", 0), robot.physics.contacts,
                            robot.min_clearance, final["safety_stops"] if final else 0, self.ball_seen,
                            self.ball_seen_now, robot.physics.pose, robot.length)
        summary.update(transport=self.transport, rate=self.rate, wall_time_s=round(wall, 3),
                       clock_held_s=round(self.heartbeats.held, 3))
        if self.domain is not None:
            summary["ros_domain_id"] = self.domain
        if final is not None and outcome == Outcome.SAFETY_STOP:
            summary["safety_stop"] = {"inst": final["inst"], "t": round(final["t"], 3), **final["detail"]}
        if final is not None and outcome == Outcome.WATCHDOG_STOP:
            summary["watchdog"] = {"inst": final["inst"], "t": round(final["t"], 3), **final["detail"]}
        if outcome == Outcome.COLLISION:
            summary["collision_inst"] = broker.get("pc", -1)
        return summary


def run_on_ros(instructions: Sequence[InstructionLike], world: World, seed: int = 0, max_time: float | None = None,
               transport: str = "ros2", rate: float = 1.0, faults: Sequence[Fault] = (),
               record: str | None = None) -> RosRun:
    """Run a mission with every node in its own process on real middleware (recording every topic
    to `record` when given: MCAP on ROS 2, a rosbag on ROS 1); always shuts down. With no
    `max_time`, the run gets the world's `time_allowed`, as in the plain sim."""
    if max_time is None:
        max_time = time_allowed(world)
    if transport == "ros1":
        return _on_ros1(instructions, world, seed, max_time, rate, faults, record)
    return _launch(instructions, world, seed, max_time, transport, rate, faults, record)


def _launch(instructions, world, seed, max_time, transport, rate, faults, record=None) -> RosRun:
    launcher = Launcher(instructions, world, seed, transport, rate, record)
    try:
        launcher.start()
        return launcher.run(max_time, faults)  # which shuts down itself when it ends
    except BaseException:
        launcher.stop()
        raise


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@contextmanager
def ros1_master():
    """A ROS 1 master of the run's own on a free loopback port (`rosmaster --core`); stopped after."""
    executable = shutil.which("rosmaster")
    if executable is None:
        from nlgraph.ros.ros1 import HOW_TO_GET_ROSPY

        raise LaunchError("rosmaster is not installed. " + HOW_TO_GET_ROSPY)
    port = _free_port()
    uri = f"http://127.0.0.1:{port}/"
    master = subprocess.Popen([executable, "--core", "-p", str(port)], stdin=subprocess.DEVNULL,
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 20.0
        while True:
            try:
                xmlrpc.client.ServerProxy(uri).getPid("/nlgraph")
                break
            except OSError:
                if master.poll() is not None or time.monotonic() > deadline:
                    raise LaunchError(f"rosmaster did not start on port {port}") from None
                time.sleep(0.1)
        yield uri
    finally:
        master.terminate()
        try:
            master.wait(timeout=STOP_GRACE)
        except subprocess.TimeoutExpired:
            master.kill()
            master.wait()


def _on_ros1(instructions, world, seed, max_time, rate, faults, record) -> RosRun:
    """rospy allows one node per process, once: the sim robot and referee run in a process of
    their own (this module's main), the seven nodes beside it, all on a master of the run's own."""
    from nlgraph.ros.ros1 import HOW_TO_GET_ROSPY

    try:
        import rospy  # noqa: F401  (only: can this Python run the nodes?)
    except ImportError:
        raise LaunchError(HOW_TO_GET_ROSPY) from None
    with ros1_master() as uri, tempfile.TemporaryDirectory(prefix="nlgraph-ros1-") as folder:
        job, answer = Path(folder) / "job.pickle", Path(folder) / "result.pickle"
        job.write_bytes(pickle.dumps((list(instructions), world, seed, max_time, rate, list(faults), record)))
        environment = {**os.environ, "ROS_MASTER_URI": uri, "ROS_HOSTNAME": "127.0.0.1"}
        referee = subprocess.run([sys.executable, "-m", "nlgraph.ros.launch", str(job), str(answer)],
                                 env=environment, stdin=subprocess.DEVNULL, capture_output=True, text=True)
        if referee.returncode != 0 or not answer.exists():
            lines = "\n".join("    " + line for line in referee.stderr.strip().splitlines()[-12:])
            raise LaunchError(f"the ROS 1 run failed (code {referee.returncode}):\n{lines}")
        result = pickle.loads(answer.read_bytes())
    if isinstance(result, LaunchError):
        raise result
    return result


def main(argv: Sequence[str]) -> int:
    """The ROS 1 referee process: run the job in `argv[0]`, write the RosRun (or LaunchError) to `argv[1]`."""
    instructions, world, seed, max_time, rate, faults, record = pickle.loads(Path(argv[0]).read_bytes())
    try:
        result: RosRun | LaunchError = _launch(instructions, world, seed, max_time, "ros1", rate, faults, record)
    except LaunchError as error:
        result = error
    Path(argv[1]).write_bytes(pickle.dumps(result))
    return 0


if __name__ == "__main__":
    from nlgraph.ros import launch  # the module by its name, so what main pickles names it so too

    sys.exit(launch.main(sys.argv[1:]))

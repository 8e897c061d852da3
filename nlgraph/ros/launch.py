"""`nlgraph run --ros2`: the thesis's seven nodes, each in its own process, and the sim as the robot
in this one; run the mission, sum it up as the in-process run does, and shut everything down.

The launcher is also the referee: it owns the physics, so it counts contacts, the goal and the
path; the broker tells it how the program ended (its `status` message), the ball tracker whether
the ball was seen.
"""

from __future__ import annotations

import json
import math
import os
import queue
import random
import signal
import subprocess
import sys
import tempfile
import time
import uuid
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from nlgraph.instruction import InstructionLike
from nlgraph.kinds import Outcome
from nlgraph.ros.runner import CONTROL_PERIOD, NODES, SERVICE_TIMEOUT, WATCHDOG
from nlgraph.sim.loop import CONTROL_EVERY, SETTLE_TIME, ball_reached
from nlgraph.sim.world import World

START_TIMEOUT = 60.0  # wall seconds for every node to start, hear the others and get its inputs
STOP_GRACE = 3.0  # wall seconds a node has to exit after SIGTERM before it is killed


class LaunchError(RuntimeError):
    """The nodes could not be started (the message says which and shows its last lines)."""


@dataclass(frozen=True, slots=True)
class Fault:
    """At `time` seconds of the run: `kill` a node, or `restart` it (kill, then start it again)."""

    time: float
    action: str
    node: str


@dataclass
class RosRun:
    summary: dict
    stopped_after_fault_s: float | None = None  # robot time from the first fault to the rover at rest
    drive_commands_after_restart: int = 0
    shutdown_s: float = 0.0
    topics: dict[str, list[str]] = field(default_factory=dict)
    path: list[tuple[float, float]] = field(default_factory=list)


def ros_environment(isolated: bool = True) -> int:
    """Loopback discovery unless the user chose otherwise (a sim needs no network). A whole run gets a
    domain of its own unless ROS_DOMAIN_ID is set, so two runs on one machine never hear each other;
    a node started alone stays on the user's domain (ROS's default 0)."""
    os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    if not isolated:
        return int(os.environ.get("ROS_DOMAIN_ID") or 0)
    if not os.environ.get("ROS_DOMAIN_ID"):
        os.environ["ROS_DOMAIN_ID"] = str(random.SystemRandom().randint(1, 101))
    return int(os.environ["ROS_DOMAIN_ID"])


class Launcher:
    def __init__(self, instructions: Sequence[InstructionLike], world: World, seed: int = 0,
                 transport: str = "ros2", rate: float = 1.0, log=None):
        from nlgraph.ros import open_link
        from nlgraph.ros.simnode import SimRobot

        self.domain = ros_environment()
        self.transport = transport
        self.rate = rate
        self.run_id = uuid.uuid4().hex[:8]
        self.world = world
        self.seed = seed
        self.log = log
        self.folder = Path(tempfile.mkdtemp(prefix="nlgraph-ros-"))
        self.instructions_file = self.folder / "instructions.json"
        self.instructions_file.write_text(json.dumps(list(instructions)), encoding="utf-8")
        self.processes: dict[str, subprocess.Popen] = {}
        self.link = open_link(transport, "sim")
        self.robot = SimRobot(world, self.link, seed)
        self.events: queue.SimpleQueue = queue.SimpleQueue()
        self.beats: dict[str, dict] = {}
        self.ball_seen = False
        self.ball_seen_now = False
        self.link.subscribe_json("heartbeat", lambda beat: self.events.put(("heartbeat", beat)))
        self.link.subscribe_json("status", lambda status: self.events.put(("status", status)))
        self.link.subscribe_json("sensors", self._on_sensors)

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
        stderr = open(self.folder / f"{name}.log", "ab")
        self.processes[name] = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=stderr, stderr=stderr)
        stderr.close()

    def kill(self, name: str) -> None:
        process = self.processes[name]
        process.kill()
        process.wait()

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
            if kind == "heartbeat" and message.get("run") == self.run_id:
                self.beats[message["node"]] = {**message, "heard_at": self.robot.now}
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
            ready = [n for n in nodes if self.beats.get(n, {}).get("ready")
                     and set(self.beats[n]["heard"]) >= others - {n}]
            if len(ready) == len(nodes):
                return
            if time.monotonic() > deadline:
                missing = ", ".join(n for n in nodes if n not in ready)
                raise LaunchError(f"these nodes did not get ready within {START_TIMEOUT:g} s: {missing}")

    def stop(self) -> float:
        """SIGTERM every node, SIGKILL what is left after STOP_GRACE; the wall seconds it took."""
        began = time.monotonic()
        for process in self.processes.values():
            if process.poll() is None:
                process.send_signal(signal.SIGTERM)
        for process in self.processes.values():
            try:
                process.wait(timeout=max(0.0, began + STOP_GRACE - time.monotonic()))
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()
        self.link.close()
        return time.monotonic() - began

    # ---- the run
    def run(self, max_time: float, faults: Sequence[Fault] = ()) -> RosRun:
        robot = self.robot
        pending = sorted(faults, key=lambda f: f.time)
        final: dict | None = None
        settle_until = math.inf
        first_fault: float | None = None
        stopped_after: float | None = None
        restarted_at: float | None = None
        drive_after_restart = 0
        began = time.monotonic()
        started_at = robot.now
        while robot.now < max_time:
            robot.step()
            if self.physics_contact():
                break
            if robot.step_count % CONTROL_EVERY:
                continue  # the rest at the control rate
            while pending and robot.now >= pending[0].time:
                fault = pending.pop(0)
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
            for status in self._drain():
                final = final or status
                settle_until = min(settle_until, robot.now + SETTLE_TIME)
            broker = self.beats.get("message_broker")
            if final is None and broker is not None and robot.now - broker["heard_at"] > 2 * WATCHDOG + SERVICE_TIMEOUT:
                final = {"outcome": str(Outcome.WATCHDOG_STOP), "inst": broker.get("pc", -1), "t": robot.now,
                         "detail": {"lost": "message_broker"}, "executed": broker.get("executed", 0), "safety_stops": 0}
                settle_until = robot.now + SETTLE_TIME
            if final is not None and (robot.at_rest or robot.now >= settle_until):
                break
            # keep to the asked rate of robot time per wall second (a slower machine just runs slower)
            lag = began + (robot.now - started_at) / self.rate - time.monotonic()
            if lag > 0:
                time.sleep(lag)
        topics = self.link.topics()
        summary = self.summary(final, robot.now, time.monotonic() - began)
        return RosRun(summary, stopped_after, drive_after_restart, self.stop(), topics, robot.path)

    def physics_contact(self) -> bool:
        return self.robot.physics.contacts > 0

    def summary(self, final: dict | None, sim_time: float, wall: float) -> dict:
        robot, world = self.robot, self.world
        x, y, heading = robot.physics.pose
        if robot.physics.contacts:
            outcome = Outcome.COLLISION
        elif final is None:
            outcome = Outcome.TIMEOUT
        else:
            outcome = Outcome(final["outcome"])
        broker = self.beats.get("message_broker", {})
        summary = {
            "outcome": outcome,
            "world": world.name,
            "seed": self.seed,
            "sim_time_s": round(sim_time, 3),
            "instructions_executed": final["executed"] if final else broker.get("executed", 0),
            "collisions": robot.physics.contacts,
            "min_clearance_in": round(robot.min_clearance, 3),
            "safety_stops": final["safety_stops"] if final else 0,
            "ball_seen": self.ball_seen,
            "ball_seen_at_end": self.ball_seen_now,
            "goal_reached": bool(world.goal and world.goal.contains(x, y)),
            "ball_reached": ball_reached(world, (x, y, heading)),
            "final_pose": {"x_in": round(x, 3), "y_in": round(y, 3), "heading_deg": round(heading % 360, 3)},
            "path_length_in": round(robot.length, 3),
            "transport": self.transport,
            "rate": self.rate,
            "ros_domain_id": self.domain,
            "wall_time_s": round(wall, 3),
        }
        if final is not None and outcome == Outcome.SAFETY_STOP:
            summary["safety_stop"] = {"inst": final["inst"], "t": round(final["t"], 3), **final["detail"]}
        if final is not None and outcome == Outcome.WATCHDOG_STOP:
            summary["watchdog"] = {"inst": final["inst"], "t": round(final["t"], 3), **final["detail"]}
        if outcome == Outcome.COLLISION:
            summary["collision_inst"] = broker.get("pc", -1)
        return summary


def run_on_ros(instructions: Sequence[InstructionLike], world: World, seed: int = 0, max_time: float = 300.0,
               transport: str = "ros2", rate: float = 1.0, faults: Sequence[Fault] = ()) -> RosRun:
    """Run a mission with every node in its own process on real middleware; always shuts down."""
    launcher = Launcher(instructions, world, seed, transport, rate)
    try:
        launcher.start()
    except BaseException:
        launcher.stop()
        raise
    try:
        return launcher.run(max_time, faults)
    except BaseException:
        launcher.stop()
        raise

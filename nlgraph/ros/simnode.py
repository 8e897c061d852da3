"""The simulated rover as a ROS robot: it publishes what a real rover's driver would (sonar ranges,
IMU, wheel odometry, camera, pan/tilt joints) plus the sim's `/clock`, and obeys `/cmd_vel` and the
pan/tilt command. A real rover's driver replaces exactly this node (docs/ros.md).

Same physics, sensors and noise as the in-process sim (nlgraph.sim.loop); what differs is that the
nodes now run beside it, not inside its step.
"""

from __future__ import annotations

import math
import time

import cv2

from nlgraph.sim.camera import BACKGROUND, ball_in_view, render
from nlgraph.sim.loop import CONTROL_EVERY, DT, FRAME_EVERY, PING_EVERY, RoverHardware, clearance, closest_approach
from nlgraph.sim.physics import Physics, RoverSpec
from nlgraph.sim.rays import RayCaster
from nlgraph.sim.world import World

COMMAND_TIMEOUT = 0.25  # seconds without /cmd_vel before the motors stop (as a rover's driver does)
BEHIND = CONTROL_EVERY * DT  # robot seconds behind the wall clock a robot may fall before it stops catching up


class Pace:
    """Robot time at `rate` robot seconds per wall second. Behind the wall clock (a slow or loaded
    machine, a hold for the nodes) it goes on from where it is, never in a burst to catch up: a
    burst runs the robot on while the nodes, starved too, react late (watchdog stops in CI)."""

    def __init__(self, rate: float, robot_time: float = 0.0):
        self.rate = rate
        self.origin = time.monotonic() - robot_time / rate

    def wait(self, robot_time: float) -> None:
        lag = self.origin + robot_time / self.rate - time.monotonic()
        if lag > 0:
            time.sleep(lag)
        elif lag < -BEHIND:
            self.origin -= lag


# The robot's clock waits for the nodes: it does not run more than NODE_LEAD robot seconds ahead of
# what a node's latest heartbeat says it has done (a beat every 0.1 s, so at most ~0.3 s of lag in
# all), for at most HOLD_LIMIT wall seconds per control tick, and never for a node silent for
# NODE_SILENT wall seconds (dead: the watchdog's business). On a loaded machine robot time then
# slows down instead of running on while a starved node reacts late (a collision in CI). A node
# starved for half a second on a 2-core machine running the test suite beside it is not dead: with
# 0.5 s the clock once ran on without a starved node, and the safety stop came too late (CI).
NODE_LEAD = 0.2
HOLD_LIMIT = 0.5
NODE_SILENT = 2.0


class Heartbeats:
    """The nodes' latest heartbeats as the robot hears them, and the clock's hold for a node that
    lags: shared by the launcher's robot and `nlgraph node sim`. `run` keeps only one run's beats."""

    def __init__(self, names: frozenset[str] | tuple[str, ...], run: str | None = None):
        self.names = frozenset(names)
        self.run = run
        self.latest: dict[str, dict] = {}
        self.held = 0.0  # wall seconds the robot's clock waited for the nodes

    def heard(self, beat: dict, robot_time: float) -> None:
        if (self.run is None or beat.get("run") == self.run) and isinstance(beat.get("node"), str):
            self.latest[beat["node"]] = {**beat, "heard_at": robot_time, "heard_wall": time.monotonic()}

    def lagging(self, robot_time: float) -> list[str]:
        """The live nodes whose latest heartbeat is more than NODE_LEAD behind the robot's clock."""
        wall = time.monotonic()
        return [name for name, beat in self.latest.items() if name in self.names
                and wall - beat["heard_wall"] < NODE_SILENT
                and 0 < beat.get("t", 0) < robot_time - NODE_LEAD]  # t 0: not started on the clock yet (a restart)

    def hold(self, robot_time: float, drain) -> None:
        """Wait (up to HOLD_LIMIT wall seconds) until no live node lags; `drain()` reads what has come in."""
        began = time.monotonic()
        while self.lagging(robot_time) and time.monotonic() < began + HOLD_LIMIT:
            time.sleep(0.002)
            drain()
        self.held += time.monotonic() - began


class SimRobot:
    def __init__(self, world: World, link, seed: int = 0, spec: RoverSpec | None = None):
        self.world = world
        self.link = link
        self.spec = spec or RoverSpec()
        self.physics = Physics(world, self.spec)
        self.caster = RayCaster(world)
        self.hardware = RoverHardware(self.physics, self.caster, seed)
        self.step_count = 0
        self.wanted = (0.0, 0.0)
        self.command_time = -math.inf
        self.last_drive_command = -math.inf  # when a command last asked the wheels to move
        self.min_clearance = clearance(self.physics)
        self.path = [self.physics.pose[:2]]
        self.length = 0.0
        self.readings = {"front": 160.0, "back": 160.0, "pan": 160.0}
        link.on_cmd_vel(self._on_cmd_vel)
        link.on_pan(self._on_pan)

    @property
    def now(self) -> float:
        return self.step_count * DT

    def _on_cmd_vel(self, speed: float, turn_rate: float) -> None:  # the link's thread: plain assignments
        self.wanted = (speed, turn_rate)
        self.command_time = self.now
        if abs(speed) > 1e-6 or abs(turn_rate) > 1e-6:
            self.last_drive_command = self.now

    def _on_pan(self, pan: float, tilt: float) -> None:
        self.hardware.head.angle, self.hardware.head.tilt = pan, tilt

    def publish_state(self, ping: bool = True, frame: bool = True, clock: bool = True) -> None:
        """Publish the robot's state at the current time (also before the clock starts, without the
        clock, so every node has its inputs at time 0 and the run starts only when all are ready)."""
        t, hardware, link = self.now, self.hardware, self.link
        hardware.new_tick(CONTROL_EVERY * DT)
        imu = hardware.imu()
        if clock:
            link.publish_clock(t)
        link.publish_imu(t, imu)
        link.publish_odom(t, hardware.pose, hardware.forward_velocity() * hardware.odometry_scale, imu["yaw_rate"])
        link.publish_joints(t, hardware.head.angle, hardware.head.tilt)
        if ping:
            self.readings = hardware.ping_all()
            for name, inches in self.readings.items():
                link.publish_range(t, name, inches)
            self.min_clearance = closest_approach(self.physics, self.min_clearance)
        if frame:
            cx, cy, facing = hardware.mount("pan")
            image = render(self.caster, self.world.ball, cx, cy, facing) \
                if ball_in_view(self.world.ball, cx, cy, facing) else BACKGROUND
            jpeg = None
            if link.listened("/camera/image_raw/compressed"):  # JPEG only for whoever views or records it
                ok, encoded = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, 80])
                jpeg = encoded.tobytes() if ok else None
            link.publish_image(t, image, jpeg)

    def step(self) -> None:
        """One physics step; the robot's topics at their rates (as the in-process sim's)."""
        step = self.step_count
        if step % CONTROL_EVERY == 0:
            self.publish_state(ping=step % PING_EVERY == 0, frame=step % FRAME_EVERY == 0)
            x, y, _ = self.hardware.pose
            self.length += math.dist(self.path[-1], (x, y))
            self.path.append((x, y))
        if self.now - self.command_time > COMMAND_TIMEOUT:
            self.wanted = (0.0, 0.0)  # the movement node went silent: never drive on an old command
        self.physics.step(*self.wanted, DT)
        self.step_count += 1

    @property
    def at_rest(self) -> bool:
        return abs(self.physics.forward_velocity) < 0.3 and abs(self.physics.body.angular_velocity) < 0.05

"""The simulation loop: a fixed timestep, seeded noise, no wall clock inside.

`simulate(instructions, world, seed, max_time)` wires the nodes to the simulated hardware, steps
physics, sensors and nodes in a fixed order, and returns the summary and the trace. The same
instructions, world and seed always give the same trace and summary.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from nlgraph.gcpause import paused_gc
from nlgraph.instruction import InstructionLike
from nlgraph.kinds import Outcome
from nlgraph.sim.broker import MessageBroker
from nlgraph.sim.bus import Bus
from nlgraph.sim.camera import background, ball_in_view, render
from nlgraph.sim.nodes import Arbiter, BallTracking, Movement, Pan, Timer, Ultrasonic, wrap
from nlgraph.sim.physics import RAY_FILTER, Physics, RoverSpec
from nlgraph.sim.rays import RayCaster
from nlgraph.sim.sensors import cone_rays, imu_reading, readings_of
from nlgraph.sim.world import World, time_allowed

DT = 0.01  # seconds of physics per step (100 Hz)
CONTROL_EVERY = 2  # steps: the nodes and the message broker run at 50 Hz
PING_EVERY = 6  # steps: ultrasonic pings at about 16.7 Hz (a multiple of CONTROL_EVERY)
FRAME_EVERY = 10  # steps: camera frames at 10 Hz
POSE_EVERY = 10  # steps between pose records in the trace
SETTLE_TIME = 3.0  # seconds allowed for the rover to come to rest after the program ends
# a rover that has moved less than this (inches, degrees) since a moment has stood still since then
STILL_IN, STILL_DEG = 0.5, 2.0
STILL_TOLD = 10.0  # seconds of standing still at a timeout worth saying (a wait may rest the rover a little)
BALL_REACH = 36.0  # inches from the rover's centre to the ball's centre that count as reaching it
BALL_FACING = 30.0  # degrees: the ball must be within this of the rover's heading
ODOMETRY_SCALE_NOISE = 0.02  # wheel encoders: σ of the run's distance scale error (2 %)


def ball_reached(world: World, pose: tuple[float, float, float]) -> bool:
    """The rover ends near the ball and facing it (the thesis's missions end at the ball)."""
    if world.ball is None:
        return False
    x, y, heading = pose
    dx, dy = world.ball.x - x, world.ball.y - y
    bearing = math.degrees(math.atan2(dy, dx))
    return math.hypot(dx, dy) <= BALL_REACH and abs((bearing - heading + 180.0) % 360.0 - 180.0) <= BALL_FACING


class PanHead:
    """The pan/tilt head: angle in degrees relative to the rover's heading."""

    def __init__(self):
        self.angle = 0.0
        self.tilt = 0.0


class RoverHardware:
    """The simulated rover's drivers: drive and IMU, ultrasonic sensors, pan head, camera."""

    def __init__(self, physics: Physics, caster: RayCaster, seed: int):
        self.physics = physics
        names = ("front", "back", "pan", "imu", "odometry")  # one generator per noise source
        self.rng = {name: np.random.default_rng(s) for name, s in zip(names, np.random.SeedSequence(seed).spawn(len(names)), strict=True)}
        # wheel encoders: a scale error (wheel diameter, slip) fixed for the run
        self.odometry_scale = 1.0 + ODOMETRY_SCALE_NOISE * float(self.rng["odometry"].normal())
        self.head = PanHead()
        self.caster = caster
        self.wanted = (0.0, 0.0)
        self._imu: dict | None = None
        self._previous_velocity = (0.0, 0.0)
        self._velocity_now = (0.0, 0.0)
        self._forward_velocity = 0.0
        self._dt = DT
        self.pose = physics.pose
        self.cones = np.zeros((3, 0))  # the last ping's ray distances: front, back, pan rows

    # drive
    def command(self, speed: float, turn_rate: float) -> None:
        self.wanted = (speed, turn_rate)

    def odometry(self, dt: float) -> float:
        """Inches the wheel encoders count this tick (as a real rover's, off by a few percent)."""
        return abs(self._forward_velocity) * dt * self.odometry_scale

    def forward_velocity(self) -> float:
        return self._forward_velocity

    def imu(self) -> dict:
        if self._imu is None:
            self._imu = imu_reading(self.physics, self.rng["imu"], self._previous_velocity, self._dt)
        return self._imu

    def new_tick(self, dt: float) -> None:
        """A new control tick. The world does not move while the nodes run, so the pose and
        velocity are read once here; the IMU is read afresh, differencing velocity over `dt`."""
        self._previous_velocity = self._velocity_now
        self._imu = None
        self._dt = dt
        velocity = self.physics.body.velocity
        self._velocity_now = (velocity.x, velocity.y)
        self._forward_velocity = self.physics.forward_velocity
        self.pose = self.physics.pose

    # sensors
    def mount(self, name: str) -> tuple[float, float, float]:
        x, y, heading = self.pose
        a = math.radians(heading)
        spec = self.physics.spec
        if name == "front":
            d, facing = spec.length / 2, a
        elif name == "back":
            d, facing = -spec.length / 2, a + math.pi
        else:
            d, facing = spec.pan_offset, a + math.radians(self.head.angle)
        return x + d * math.cos(a), y + d * math.sin(a), facing

    def ping_all(self) -> dict[str, float]:
        """One ping of the front, back and pan-head sensors (their cones' rays kept for recordings)."""
        names = ("front", "back", "pan")
        self.cones = cone_rays(self.caster, [self.mount(n) for n in names])
        readings = readings_of(self.cones, [self.rng[n] for n in names])
        return dict(zip(names, readings, strict=True))


class Observer(Protocol):
    """Watches a run from outside (recordings, a live view): called after each control tick
    with that tick's camera frame (every FRAME_EVERY steps, else None), whether the sonars
    pinged, and the broker's new events; then once with the result."""

    def tick(self, sim: Simulation, now: float, frame: np.ndarray | None, pinged: bool, events: list) -> None: ...

    def finish(self, sim: Simulation, result: SimResult) -> None: ...


@dataclass
class SimResult:
    summary: dict
    trace: list[dict] = field(default_factory=list)
    path: list[tuple[float, float]] = field(default_factory=list)
    starts: list[tuple[int, float, float]] = field(default_factory=list)  # (inst, x, y)


def summarize(outcome: Outcome, world: World, seed: int, sim_time: float, executed: int, contacts: int,
              min_clearance: float, safety_stops: int, ball_seen: bool, ball_seen_at_end: bool,
              pose: tuple[float, float, float], path_length: float) -> dict:
    """A run's summary (`run --format json`; docs/sim.md), the same for the in-process and ROS runs."""
    x, y, heading = pose
    return {
        "outcome": outcome,
        "world": world.name,
        "seed": seed,
        "sim_time_s": round(sim_time, 3),
        "instructions_executed": executed,
        "collisions": contacts,
        "min_clearance_in": round(min_clearance, 3),
        "safety_stops": safety_stops,
        "ball_seen": ball_seen,
        "ball_seen_at_end": ball_seen_at_end,
        "goal_reached": bool(world.goal and world.goal.contains(x, y)),
        "ball_reached": ball_reached(world, pose),
        "final_pose": {"x_in": round(x, 3), "y_in": round(y, 3), "heading_deg": round(heading % 360, 3)},
        "path_length_in": round(path_length, 3),
    }


def clearance(physics: Physics) -> float:
    """Distance (inches) from the rover's outline to the nearest solid: the closest of the
    distances measured from its corners and edge midpoints."""
    x, y, heading = physics.pose
    c, s = math.cos(math.radians(heading)), math.sin(math.radians(heading))
    half_l, half_w = physics.spec.length / 2, physics.spec.width / 2
    best = 400.0
    for u, v in ((1, 1), (1, -1), (-1, 1), (-1, -1), (1, 0), (-1, 0), (0, 1), (0, -1)):
        px, py = x + u * half_l * c - v * half_w * s, y + u * half_l * s + v * half_w * c
        hit = physics.space.point_query_nearest((px, py), 400, RAY_FILTER)
        if hit is not None:
            best = min(best, max(0.0, hit.distance))
    return best


def closest_approach(physics: Physics, so_far: float) -> float:
    """min(so_far, clearance(physics)), skipping the eight queries when one at the centre proves
    they cannot go lower: every point of the outline lies within the half-diagonal of the centre,
    so none can be nearer a solid than the centre's distance minus it. Same result, a fraction of
    the queries while the rover is away from walls."""
    spec = physics.spec
    reach = math.hypot(spec.length / 2, spec.width / 2)
    x, y, _ = physics.pose
    hit = physics.space.point_query_nearest((x, y), so_far + reach, RAY_FILTER)
    if hit is None or hit.distance - reach >= so_far:
        return so_far
    return min(so_far, clearance(physics))


class Simulation:
    """One run: set up the world, the rover's simulated hardware and the thesis's nodes on a bus;
    advance one physics step at a time (the nodes run every CONTROL_EVERY steps); sum it up."""

    def __init__(self, instructions: Sequence[InstructionLike], world: World, seed: int = 0, spec: RoverSpec | None = None,
                 record_trace: bool = True, cull_camera: bool = True, observer: Observer | None = None):
        self.world = world
        self.instructions = instructions
        self.observer = observer
        self.seed = seed
        self.spec = spec or RoverSpec()
        self.record_trace = record_trace
        self.cull_camera = cull_camera
        self.physics = Physics(world, self.spec)
        self.caster = RayCaster(world)
        self.hardware = RoverHardware(self.physics, self.caster, seed)
        self.bus = Bus()
        Arbiter(self.bus.port("arbiter"))
        self.movement = Movement(self.bus.port("movement"), self.hardware, self.spec)
        self.pan = Pan(self.bus.port("pan"), self.hardware.head)
        self.ultrasonic = Ultrasonic(self.bus.port("ultrasonic"), self.hardware)
        self.timer = Timer(self.bus.port("timer"))
        self.tracking = BallTracking(self.bus.port("ball_tracking"))
        self.broker = MessageBroker(self.bus.port("message_broker"), instructions, self.spec.acceleration)
        self.camera_port = self.bus.port("camera")
        self.empty_view = background()
        self.empty_view.flags.writeable = False  # the same pixels every time (ball tracking may reuse its answer)
        self.trace: list[dict] = []
        self.path = [self.physics.pose[:2]]
        self.starts: list[tuple[int, float, float]] = []
        self.seen_events = 0
        self.min_clearance = clearance(self.physics)
        self.length = 0.0
        self.settle_until: float | None = None
        self.still_at = self.physics.pose  # where the rover last moved to, and when
        self.moved_at = 0.0

    def run(self, max_time: float, progress=None) -> SimResult:
        steps = int(round(max_time / DT))
        step = 0
        for step in range(steps + 1):
            if self.physics.contacts:
                break
            if step % CONTROL_EVERY == 0 and self.control_tick(step):
                break
            self.physics.step(*self.hardware.wanted, DT)
            if progress is not None and step % 500 == 0:
                progress(step * DT, max_time)
        return self.result(step * DT)

    def control_tick(self, step: int) -> bool:
        """The nodes' turn (the world stands still meanwhile); True when the run is over."""
        now = step * DT
        control_dt = CONTROL_EVERY * DT
        hardware, tracking, ultrasonic, broker = self.hardware, self.tracking, self.ultrasonic, self.broker
        hardware.new_tick(control_dt)
        x, y, heading = hardware.pose
        sx, sy, sheading = self.still_at
        if abs(x - sx) + abs(y - sy) > STILL_IN or abs(wrap(heading - sheading)) > STILL_DEG:
            self.still_at, self.moved_at = hardware.pose, now
        self.length += math.dist(self.path[-1], (x, y))
        self.path.append((x, y))
        if step % PING_EVERY == 0:
            ultrasonic.ping()
            self.min_clearance = closest_approach(self.physics, self.min_clearance)
            if self.record_trace:
                self.trace.append({"t": round(now, 3), "event": "sensors", "front_in": round(ultrasonic.latest["front"], 2),
                                   "back_in": round(ultrasonic.latest["back"], 2),
                                   "pan_in": round(ultrasonic.latest["pan"], 2),
                                   "pan_deg": hardware.head.angle, "ball_seen": tracking.seen})
        frame = None
        if step % FRAME_EVERY == 0:
            cx, cy, facing = hardware.mount("pan")
            visible = not self.cull_camera or ball_in_view(self.world.ball, cx, cy, facing)
            frame = render(self.caster, self.world.ball, cx, cy, facing) if visible else self.empty_view
            self.camera_port.publish("/camera1/image_raw", {"frame": frame})
        if self.record_trace and step % POSE_EVERY == 0:
            self.trace.append({"t": round(now, 3), "event": "pose", "x_in": round(x, 3), "y_in": round(y, 3),
                               "heading_deg": round(heading % 360, 3)})
        self.timer.update(now)
        self.bus.spin()
        broker.tick(now)
        self.bus.spin()
        self.pan.update(control_dt)
        self.movement.update(control_dt)
        self.bus.spin()
        for event in broker.events[self.seen_events:]:
            if event.kind == "start":
                self.starts.append((event.inst, x, y))
            if self.record_trace:
                self.trace.append({"t": round(event.time, 3), "event": "instruction_" + event.kind
                                   if event.kind in ("start", "end") else event.kind, "inst": event.inst, **event.detail})
        if self.observer is not None:
            self.observer.tick(self, now, frame, step % PING_EVERY == 0, broker.events[self.seen_events:])
        self.seen_events = len(broker.events)
        if broker.outcome is not None:
            # the system stop is out: let the rover come to rest, so a late contact still counts
            self.settle_until = now + SETTLE_TIME if self.settle_until is None else self.settle_until
            if self.movement.mode == "idle" or now >= self.settle_until:
                return True
        return False

    def result(self, sim_time: float) -> SimResult:
        physics, broker, tracking, world = self.physics, self.broker, self.tracking, self.world
        if physics.contacts:  # a contact is a collision even after a safety stop
            outcome = Outcome.COLLISION
            self.trace.append({"t": round(sim_time, 3), "event": "collision", "inst": broker.pc})
        elif broker.outcome is None:
            outcome = Outcome.TIMEOUT
        else:
            outcome = broker.outcome
        summary = summarize(outcome, world, self.seed, sim_time, broker.executed, physics.contacts,
                            self.min_clearance, broker.safety_stops, tracking.ever_seen, tracking.seen,
                            physics.pose, self.length)
        stop = next((e for e in broker.events if e.kind == "safety_stop"), None)
        if stop is not None:
            summary["safety_stop"] = {"inst": stop.inst, "t": round(stop.time, 3), **stop.detail}
        if outcome == Outcome.COLLISION:
            summary["collision_inst"] = broker.pc
        if outcome == Outcome.TIMEOUT and broker.echo_read is not None:
            inst, t, distance, reading = broker.echo_read
            summary["echo_read"] = {"inst": inst, "t": round(t, 3), "distance_in": round(distance, 2),
                                    "reading_in": round(reading, 2), "reads": broker.echo_reads}
        if outcome == Outcome.TIMEOUT and sim_time - self.moved_at >= STILL_TOLD:  # stuck, not slow: say where
            latest = self.ultrasonic.latest
            summary["still"] = {"since_s": round(self.moved_at, 2), "inst": broker.pc,
                                "front_in": round(latest["front"], 2), "back_in": round(latest["back"], 2)}
        result = SimResult(summary, self.trace, self.path, self.starts)
        if self.observer is not None:
            self.observer.finish(self, result)
        return result


@paused_gc
def simulate(instructions: Sequence[InstructionLike], world: World, seed: int = 0, max_time: float | None = None,
             spec: RoverSpec | None = None, record_trace: bool = True, progress=None,
             cull_camera: bool = True, observer: Observer | None = None) -> SimResult:
    """Run `instructions` in `world`: the same instructions, world and seed give the same result.
    With no `max_time`, the run gets the world's `time_allowed`. An observer (a recording) sees
    every control tick; it cannot change the run."""
    if max_time is None:
        max_time = time_allowed(world)
    if observer is not None:
        cull_camera = False  # a recording shows every frame (culling changes no result: tests)
    return Simulation(instructions, world, seed, spec, record_trace, cull_camera, observer).run(max_time, progress)

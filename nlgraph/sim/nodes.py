"""The thesis's runtime nodes (section 5.3) other than the message broker: arbiter, movement, pan,
ultrasonic, timer and ball tracking. Each talks only through its Port and drives or reads its
hardware through a small driver object (the simulator's now, a real rover's later)."""

from __future__ import annotations

import math

import numpy as np

from nlgraph.sim.align import WALL_OFFSET, HeadingTrim
from nlgraph.sim.camera import track_ball
from nlgraph.vocabulary import DEFAULT_SPEED

VEER_DEGREES = 8.0
# A veer held on and on means the straight line itself is off (the rover set out askew): after
# VEER_PATIENCE inches of one veer, the heading straight moves hold creeps the veer's way, so no
# misalignment is beyond correction. Veers that alternate about a wall's setpoint never creep. In
# inches, not seconds, so a slow rover is as patient: 84 in at 8° is 11.7 in sideways, more than
# any return to a setpoint needs in the corridors the thesis's missions were written for (36 in
# and up: bench/success.py, where a shorter patience cost table 6.5 in 36-in corridors).
VEER_CREEP = 0.25  # degrees per inch travelled
VEER_PATIENCE = 84.0  # inches
HEADING_GAIN = 3.0  # rad/s of turn per radian of heading error
MAX_HOLD_RATE = 1.5
PAN_ANGLES = {"left": 90.0, "right": -90.0, "center": 0.0}
TILT_ANGLES = {"up": 20.0, "down": -20.0}
PAN_RATE = 180.0  # degrees per second
# a head that moved reports done only after it has rested this long: a servo settles, and the camera's
# next frame (10 Hz) shows what the head now faces, so `pan left, if the camera sees the ball` does not
# test the frame taken on the way (a right-hand follower 10 in from the ball at a dead end read no
# ball, turned round and met it)
PAN_SETTLE = 0.12  # seconds
STOPPED_SPEED = 0.3  # inches per second
TURN_GAIN = 4.0  # rad/s of turn per radian still to turn, near the end of a turn
MIN_TURN_RATE = 0.15  # rad/s: the slowest a turn goes before it ends
TURN_TOLERANCE = 0.3  # degrees


def wrap(angle: float) -> float:
    """An angle in degrees folded into (-180, 180]."""
    return (angle + 180.0) % 360.0 - 180.0


class Arbiter:
    """Routes each instruction's node data to the node's topic; on system stop, stops every node."""

    NODES = ("movement", "pan", "timer", "ultrasonic")

    def __init__(self, port):
        self.port = port
        port.subscribe("instruction", self.on_instruction)
        port.subscribe("status", self.on_status)

    def on_instruction(self, message: dict) -> None:
        for node in self.NODES:
            if isinstance(message.get(node), dict):
                self.port.publish(node, {"inst_count": message["inst_count"], **message[node]})

    def on_status(self, message: dict) -> None:
        if message.get("status") == "system_stop":
            self.port.publish("movement", {"inst_count": -1, "direction": "stop"})
            self.port.publish("timer", {"inst_count": -1, "cancel": True})


class Movement:
    """Drives the rover: straight moves hold a reference heading (the thesis's movement node keeps
    the vehicle on a straight path), veers bend a few degrees off it while driving on, turns pivot
    in place (skid steer, as the thesis's four-wheel car turns) until the IMU heading has changed
    by the asked angle."""

    def __init__(self, port, drive, spec):
        self.port = port
        self.drive = drive  # .imu() -> dict, .command(speed, turn_rate), .forward_velocity(), .odometry(dt)
        self.spec = spec
        self.speed_setting = DEFAULT_SPEED
        self.motion_speed: float | None = None  # a speed given with the current motion only ("slowly")
        self.reference = None  # heading (degrees) the straight moves hold
        self.trim = HeadingTrim()  # what the walls a follow ran along turned that heading by
        self.mode = "idle"
        self.inst = -1
        self.sign = 1.0
        self.goal = None
        self.turned = 0.0
        self.last_heading = None
        self.travelled = 0.0
        self.veer_held = 0.0  # inches driven in the current veer without a break
        self.position = (0.0, 0.0)  # dead reckoning from the wheels and the IMU, from where it started
        self.odometer = 0.0  # inches the wheels have counted, all motions together
        port.subscribe("movement", self.on_movement)
        port.advertise("get_movement_data", self.get_data)
        port.advertise("set_movement_data", self.set_data)

    def get_data(self, request: dict) -> dict:
        moving = {"forward": "forward", "veer_left": "forward", "veer_right": "forward", "backward": "backward",
                  "pivot": "forward" if self.spec.turning_radius > 0 else "turning"}.get(self.mode)
        # degrees still to turn in place, counterclockwise positive (None: open-ended, or no turn)
        to_go = self.sign * (self.goal - self.turned) if self.mode == "pivot" and self.goal is not None else None
        return {"direction": moving, "speed": self.drive.forward_velocity(), "speed_setting": self.speed_setting,
                "pose": [*self.position, self.drive.imu()["heading"]], "odometer": self.odometer,
                "mode": self.mode, "held_heading": self.reference, "turn_to_go": to_go}

    def set_data(self, request: dict) -> dict:
        if request.get("set_param") == "speed":
            self.speed_setting = float(request["value"])
        elif request.get("set_param") == WALL_OFFSET and self.reference is not None:  # nlgraph/sim/align.py
            self.reference = wrap(self.reference + self.trim.correction(float(request["value"])))
        return {"ok": True}

    def on_movement(self, message: dict) -> None:
        heading = self.drive.imu()["heading"]
        if self.reference is None:
            self.reference = heading
        direction = message.get("direction")
        self.inst = message.get("inst_count", -1)
        self.goal = None
        self.travelled = 0.0
        self.turned = 0.0
        self.last_heading = heading
        speed = message.get("speed")
        self.motion_speed = float(speed) if isinstance(speed, (int, float)) and not isinstance(speed, bool) else None
        if direction == "stop":
            if self.mode == "pivot":
                self.reference = heading  # a timed or open-ended turn ends wherever it got to
                self.trim.restart()
            self.mode = "stopping"
        elif direction in ("forward", "backward", "veer_left", "veer_right"):
            if direction != self.mode:
                self.veer_held = 0.0
            self.mode = "backward" if direction == "backward" else direction
            self.goal = message.get("distance")
        elif direction in ("left", "right", "around"):
            self.mode = "pivot"
            self.sign = -1.0 if direction == "right" else 1.0
            self.goal = message.get("angle")

    def _reckon(self, heading: float, dt: float) -> float:
        """Where the rover is, as its wheels and IMU tell it (the safety stop's memory is kept in this
        frame); returns the inches the wheels counted this tick."""
        counted = self.drive.odometry(dt)
        step = math.copysign(counted, self.drive.forward_velocity())
        x, y = self.position
        a = math.radians(heading)
        self.position = (x + step * math.cos(a), y + step * math.sin(a))
        self.odometer += counted
        return counted

    def _done(self) -> None:
        self.port.publish("sensors", {"sensor": "movement", "inst_count": self.inst, "achieved": True})

    def update(self, dt: float) -> None:
        imu = self.drive.imu()
        heading = imu["heading"]
        counted = self._reckon(heading, dt)
        if self.reference is None:
            self.reference = heading
        setting = self.motion_speed if self.motion_speed is not None else self.speed_setting
        top = self.spec.top_speed * setting / 100.0
        speed, rate = 0.0, 0.0
        if self.mode in ("forward", "backward", "veer_left", "veer_right"):
            offset = {"veer_left": VEER_DEGREES, "veer_right": -VEER_DEGREES}.get(self.mode, 0.0)
            if offset:  # (a new motion command of another kind restarts veer_held: on_movement)
                self.veer_held += counted
                if self.veer_held > VEER_PATIENCE:
                    creep = math.copysign(VEER_CREEP * counted, offset)
                    self.reference = wrap(self.reference + creep)
                    self.trim.moved(creep)
            error = math.radians(wrap(self.reference + offset - heading))
            rate = max(-MAX_HOLD_RATE, min(MAX_HOLD_RATE, HEADING_GAIN * error))
            speed = -top if self.mode == "backward" else top
            self.travelled += counted
            if self.goal is not None and self.travelled >= self.goal:
                self.mode = "stopping"
                self.goal = None
                self._done()
                speed, rate = 0.0, 0.0
        elif self.mode == "pivot":
            self.turned += abs(wrap(heading - self.last_heading))
            self.last_heading = heading
            rate = self.sign * self.spec.pivot_rate * setting / 50.0  # the set speed scales the turn too
            if self.goal is not None:
                remaining = self.goal - self.turned
                # slow down toward the angle (the IMU measures it), as a servo loop would
                rate = math.copysign(min(abs(rate), max(MIN_TURN_RATE, TURN_GAIN * math.radians(remaining))), rate)
                braking = math.degrees(imu["yaw_rate"] ** 2 / (2 * self.spec.angular_acceleration))
                if remaining <= max(braking, TURN_TOLERANCE):
                    self.reference = wrap(self.reference + self.sign * self.goal)
                    self.mode = "stopping"
                    self.goal = None
                    self._done()
                    speed, rate = 0.0, 0.0
            if self.mode == "pivot":  # a car's turn: the arc's forward speed follows the turn rate
                speed = abs(rate) * self.spec.turning_radius
        elif self.mode == "stopping":
            if abs(self.drive.forward_velocity()) < STOPPED_SPEED and abs(imu["yaw_rate"]) < 0.05:
                self.mode = "idle"
                self._done()
        self.drive.command(speed, rate)


class Pan:
    """Turns the pan/tilt head to left, right, center (pan) or up, down (tilt) at servo speed."""

    def __init__(self, port, head):
        self.port = port
        self.head = head  # .angle (degrees, 0 = ahead), .tilt
        self.target = None
        self.settling = 0.0  # seconds still to rest before reporting done
        self.inst = -1
        port.subscribe("pan", self.on_pan)

    def on_pan(self, message: dict) -> None:
        direction: str = message["direction"]
        self.inst = message.get("inst_count", -1)
        before = (self.head.angle, self.head.tilt)
        if direction in TILT_ANGLES:
            self.head.tilt = TILT_ANGLES[direction]
            self.target = self.head.angle
        else:
            self.target = PAN_ANGLES.get(direction, 0.0)
            if direction == "center":
                self.head.tilt = 0.0
        # a head already where it is asked to face has nothing to settle (a follow asks every pass)
        self.settling = PAN_SETTLE if (self.target, self.head.tilt) != before else 0.0

    def update(self, dt: float) -> None:
        if self.target is None:
            return
        step = PAN_RATE * dt
        delta = self.target - self.head.angle
        if abs(delta) > step:
            self.head.angle += math.copysign(step, delta)
            return
        self.head.angle = self.target
        if self.settling > 1e-9:
            self.settling -= dt
            return
        self.target = None
        self.port.publish("sensors", {"sensor": "pan", "inst_count": self.inst, "achieved": True})


class Ultrasonic:
    """Publishes the front and back sensors regularly; the pan sensor is read on request
    (the `get_ultrasonic_data` service), returning its latest ping."""

    def __init__(self, port, sensors):
        self.port = port
        self.sensors = sensors  # .ping_all() -> inches for "front", "back", "pan"
        self.latest = {"front": 160.0, "back": 160.0, "pan": 160.0}
        self.running = True
        port.advertise("get_ultrasonic_data", self.get_data)
        port.subscribe("status", self.on_status)

    def on_status(self, message: dict) -> None:
        self.running = message.get("status") != "system_stop"

    def get_data(self, request: dict) -> float:
        param: str = request["param"]
        return {"forward_distance": self.latest["front"], "back_distance": self.latest["back"]}.get(param, self.latest["pan"])

    def ping(self) -> None:
        self.latest.update(self.sensors.ping_all())
        if self.running:
            self.port.publish("sensors", {"sensor": "ultrasonic", "front": self.latest["front"],
                                          "back": self.latest["back"]})


class Timer:
    """One timer instance per request; publishes back with the requesting inst_count when done."""

    def __init__(self, port):
        self.port = port
        self.now = 0.0
        self.timers: list[tuple[float, int]] = []
        port.subscribe("timer", self.on_timer)

    def on_timer(self, message: dict) -> None:
        if message.get("cancel"):
            self.timers.clear()
            return
        self.timers.append((self.now + float(message["time"]), message["inst_count"]))

    def update(self, now: float) -> None:
        self.now = now
        due = [t for t in self.timers if t[0] <= now + 1e-9]
        self.timers = [t for t in self.timers if t[0] > now + 1e-9]
        for _, inst in due:
            self.port.publish("sensors", {"sensor": "timer", "inst_count": inst, "achieved": True})


class BallTracking:
    """Looks for the orange ball in each camera frame with OpenCV and reports on `sensors`."""

    def __init__(self, port):
        self.port = port
        self.seen = False
        self.ever_seen = False
        self._frame: np.ndarray | None = None
        self._answer: tuple = (False, None, 0.0)
        port.subscribe("/camera1/image_raw", self.on_image)

    def on_image(self, message: dict) -> None:
        frame: np.ndarray = message["frame"]
        if frame is not self._frame or frame.flags.writeable:  # a read-only frame seen last time: same answer
            self._frame, self._answer = frame, track_ball(frame)
        seen, cx, area = self._answer
        self.seen = seen
        self.ever_seen |= seen
        self.port.publish("sensors", {"sensor": "ball", "seen": seen, "x": cx, "area": area})

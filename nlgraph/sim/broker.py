"""The message broker (thesis section 5.3): runs the instruction graph, owns the collision stop.

GET and SET run at once; a RUN sends its node data (through the arbiter) and blocks until every
active parameter is achieved; CHECK and LOOP route on their condition; a loop_wait blocks while its
condition holds. One pass of a loop ends the broker's turn for this tick, so a loop whose body does
not block still lets the world move.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence
from dataclasses import dataclass

from nlgraph.instruction import InstructionLike, awaited
from nlgraph.sim.align import WALL_OFFSET, WallAlignment
from nlgraph.sim.echoes import HALF_CONE, LOST_MARGIN, NEAR, NEAR_IN_A_TURN, SEEN_THROUGH, SENSOR_OFFSET, EchoMemory
from nlgraph.conditions import evaluate
from nlgraph.kinds import Outcome
from nlgraph.vocabulary import BROADCAST, SENSOR_RANGE, TIMER_PREFIX, VARIABLES

MAX_PER_TICK = 500
SAFETY_MARGIN = 2.0  # inches kept between the rover and what its sensor sees when it stops
SENSOR_LATENCY = 0.1  # seconds between two pings plus the time to react
# A 10 x 7 in rover (and its 0.2-in shell) turning in place sweeps its corners 1.3 in past its
# ends, where the end sensors sit. A turn brings nothing nearer the rover's centre, so what an end
# sensor hears farther than that is never met: no braking margin, only three times the sensor's
# noise (0.3 in), so a single ping does not stop a turn that has room.
PING_NOISE = 3 * 0.3
PIVOT_CLEARANCE = 1.3 + PING_NOISE
# Less of a turn sweeps less: a point the cone heard, up to HALF_CONE off the rover's axis, meets
# the rover's end (half its length and shell) only once the turn has brought its bearing that
# much further round, and past the corner's bearing the whole sweep is PIVOT_CLEARANCE. The angle
# still to turn is taken with TURN_OVERSHOOT more, as the turn brakes past its end.
END_REACH = 5.0 + 0.2
SIDE_REACH = 3.5 + 0.2
CORNER_BEARING = math.degrees(math.atan2(SIDE_REACH, END_REACH))
TURN_OVERSHOOT = 3.0
# Its corners sweep 6.3 in from its centre to either side as well. The pan sensor, turned to a side,
# hears that side's wall from 2 in ahead of the centre, about as far as from the centre: nearer
# than this (and the noise), a turn in place would meet that wall.
PIVOT_SIDE_CLEARANCE = 6.3 + PING_NOISE
# What the pan head heard at a side, at rest there, holds for a turn in place after it has turned
# away (a follow looks to its other side before it turns), while the rover's centre stays this near
# where it was heard: a turn in place brings no wall nearer the centre.
SIDE_KEPT = 2.0
GUARDED_WHEN = {"forward_distance": "forward", "back_distance": "backward"}  # the sensor that faces the motion


@dataclass(slots=True)
class Event:
    time: float
    kind: str  # start | end | safety_stop | finished
    inst: int
    detail: dict


_OPERATORS = {"less": operator.lt, "greater": operator.gt, "equal": lambda a, b: abs(a - b) < 0.5,
              "not_equal": lambda a, b: abs(a - b) >= 0.5, "less_equal": operator.le, "greater_equal": operator.ge}


def compare(left, op: str, right) -> bool:
    if isinstance(left, bool) or isinstance(right, bool):
        return (bool(left) == bool(right)) == (op == "equal") if op in ("equal", "not_equal") else False
    return _OPERATORS[op](left, right)


def pivot_clearance(turn_to_go: float | None) -> float:
    """What an end sensor must hear beyond for a turn in place with `turn_to_go` degrees left
    (None: an open-ended turn, or a movement node that does not say)."""
    if turn_to_go is None:
        return PIVOT_CLEARANCE
    bearing = min(HALF_CONE + abs(turn_to_go) + TURN_OVERSHOOT, CORNER_BEARING)
    return min(PIVOT_CLEARANCE, END_REACH / math.cos(math.radians(bearing)) - SENSOR_OFFSET + PING_NOISE)


def swept(point: tuple[float, float], pose, turn_to_go: float | None) -> bool:
    """Whether a turn in place from `pose` with `turn_to_go` degrees left (counterclockwise
    positive; None: open-ended) swings the rover's body, a ping's noise wider, over `point`."""
    x, y, heading = pose
    distance = math.hypot(point[0] - x, point[1] - y)
    if turn_to_go is None or distance >= PIVOT_SIDE_CLEARANCE:
        return distance < PIVOT_SIDE_CLEARANCE
    bearing = math.degrees(math.atan2(point[1] - y, point[0] - x)) - heading
    total = abs(turn_to_go) + TURN_OVERSHOOT
    steps = int(total) + 1  # a degree at a time: the body's edge moves under 0.2 in per step
    for k in range(steps + 1):
        off = math.radians(bearing - math.copysign(total * k / steps, turn_to_go))
        if abs(distance * math.cos(off)) <= END_REACH + PING_NOISE and \
                abs(distance * math.sin(off)) <= SIDE_REACH + PING_NOISE:
            return True
    return False


def _default(name: str) -> float | bool:
    """A broadcast reading's value before the first message (every broadcast variable has one)."""
    default = VARIABLES[name].default
    assert default is not None, name
    return default


class MessageBroker:
    def __init__(self, port, instructions: Sequence[InstructionLike], deceleration: float,
                 latency: float = SENSOR_LATENCY):
        self.port = port
        self.instructions = instructions
        self.deceleration = deceleration
        self.latency = latency  # seconds from a ping to the wheels' answer (more where messages travel further)
        self.pc = 0 if instructions else -1
        self.variables: dict[str, object] = {n: v.default for n, v in VARIABLES.items()
                                             if not v.live and v.default is not None}
        self.live: dict[str, float | bool] = {n: _default(n) for n in BROADCAST}
        self.pending: dict[str, bool] | None = None
        self.outcome: Outcome | None = None
        self.events: list[Event] = []
        self.executed = 0
        self.now = 0.0
        self.safety_stops = 0
        self.expired: set[int] = set()  # instructions whose timer has run out (the live values timer_N)
        self.echoes = {"forward_distance": EchoMemory(), "back_distance": EchoMemory()}
        # what that memory holds in the rover's way, as far from the sensor as a reading is (None: nothing)
        self.remembered: dict[str, float | None] = {"forward_distance": None, "back_distance": None}
        self.pan_side = 0  # +1 or -1: the last pan instruction turned the pan head left or right
        self.side_heard: dict[int, tuple[float, float, float]] = {}  # side -> (pan reading, x, y) it was last heard at
        # the last read of a distance that gave a remembered echo in place of the reading (instruction,
        # time, the echo's distance, the reading), and how many reads did: a run that waits on and on
        # for a clear way ahead says why, though the sensor reads farther
        self.echo_read: tuple[int, float, float, float] | None = None
        self.echo_reads = 0
        self.alignment = WallAlignment()
        port.subscribe("sensors", self.on_sensors)

    # ---- inputs
    def on_sensors(self, message: dict) -> None:
        sensor = message.get("sensor")
        if sensor == "ultrasonic":
            self.live["forward_distance"] = message["front"]
            self.live["back_distance"] = message["back"]
            if self.outcome is None:
                motion = self.port.call("get_movement_data", {})
                # the pan sensor is asked once a ping, and only with the head turned to a side
                side = float(self.port.call("get_ultrasonic_data", {"param": "pan"})) if self.pan_side else None
                self._safety(motion, side)
                self._align(motion, side)
                self._hear_side(motion, side)
        elif sensor == "ball":
            self.live["ball_seen"] = bool(message["seen"])
        elif sensor in ("timer", "movement", "pan"):
            if sensor == "timer":
                self.expired.add(message["inst_count"])
            if self.pending is not None and message.get("inst_count") == self.pc and sensor in self.pending:
                self.pending[sensor] = True

    def _safety(self, motion: dict, side: float | None) -> None:
        """Stop before a collision. Driving forward (veers too), the front sensor guards; reversing,
        the back one; the distance needed grows with speed (reaction plus braking distance), and
        it holds for what that sensor heard earlier and its cone has lost (`_remembered_ahead`). A
        turn in place sweeps the rover's corners past its ends, so both ends must have room."""
        direction = motion["direction"]
        guards: tuple[tuple[str, float], ...]
        swept = self._remembered_in_the_sweep(motion) if direction == "turning" else None
        for sensor, memory in self.echoes.items():  # a memory lasts while the rover drives one way (below)
            if direction is None:
                # a stop between two steps the same way: what is still in the way is what a test
                # between them reads; a ping from where the last one was adds nothing to the memory
                self.remembered[sensor] = self._remembered_ahead(sensor, motion, hear=False) if memory.points else None
            elif direction == "turning":
                # a turn in place sweeps both cones over what lies around the rover: the pings at
                # one heading rub out the arcs of the others where nothing stands, and what is left
                # is there, though the drive after it may start too near to hear it in its cone
                self.remembered[sensor] = self._remembered_ahead(sensor, motion, near=NEAR_IN_A_TURN)
            elif direction != GUARDED_WHEN[sensor]:
                memory.clear()
                self.remembered[sensor] = None
        if swept is not None:
            self._safety_stop(*swept, remembered=True)
            return
        if direction == "turning":
            needed = pivot_clearance(motion.get("turn_to_go"))
            guards = (("forward_distance", needed), ("back_distance", needed))
            if side is not None and side < PIVOT_SIDE_CLEARANCE:
                self._safety_stop("pan", side)
                return
            x, y, _ = motion["pose"]
            for side_heard, (heard, hx, hy) in self.side_heard.items():
                if side_heard != self.pan_side and heard < PIVOT_SIDE_CLEARANCE and math.hypot(x - hx, y - hy) < SIDE_KEPT:
                    self._safety_stop("pan", heard, remembered=True)
                    return
        elif direction in ("forward", "backward"):
            speed = abs(motion["speed"])
            stopping = SAFETY_MARGIN + speed * self.latency + speed * speed / (2 * self.deceleration)
            guard = "forward_distance" if direction == "forward" else "back_distance"
            guards = ((guard, stopping),)
            remembered = self.remembered[guard] = self._remembered_ahead(guard, motion)
            if remembered is not None and remembered < stopping and self.live[guard] > remembered + SEEN_THROUGH:
                self._safety_stop(guard, remembered, remembered=True)
                return
        else:
            return
        for guard, needed in guards:
            if self.live[guard] < needed:
                self._safety_stop(guard, self.live[guard])
                return

    def _align(self, motion: dict, side: float | None) -> None:
        """While a follow drives on with the pan head turned to a side, tell the movement node how
        far the wall it hears there runs off the heading straight moves hold (nlgraph/sim/align.py)."""
        # (a movement node that reports no mode or held heading, as a stand-in may not, is never aligned)
        driving = motion.get("mode") in ("forward", "veer_left", "veer_right")
        stopped = self.outcome is not None  # (_safety may just have stopped the mission)
        if stopped or not driving or side is None or motion.get("held_heading") is None:
            self.alignment.reset()
            return
        if self.pending is not None and "pan" in self.pending:
            return  # the head may still be on its way (a follow's pass asks it to its side each time)
        wall_off = self.alignment.hear(self.pan_side, side, motion["odometer"], motion["pose"][2],
                                       motion["held_heading"], motion["mode"] != "forward")
        if wall_off is not None:
            self.port.call("set_movement_data", {"set_param": WALL_OFFSET, "value": wall_off})

    def _remembered_in_the_sweep(self, motion: dict) -> tuple[str, float] | None:
        """(sensor, inches from the rover's centre) of a thing an end sensor heard on the drive
        before a turn in place, or in the turn, that lies within its corners' sweep: the rover drove
        past it, out of the cone, and the turn swings a corner into it."""
        x, y, _ = motion["pose"]
        to_go = motion.get("turn_to_go")
        for sensor, memory in self.echoes.items():
            near = min((math.hypot(px - x, py - y) for px, py, _, _ in memory.points
                        if swept((px, py), motion["pose"], to_go)), default=None)
            if near is not None:
                return sensor, near
        return None

    def _hear_side(self, motion: dict, side: float | None) -> None:
        """Keep what the pan head hears at the side it has come to rest at, and where (`SIDE_KEPT`)."""
        if self.outcome is None and side is not None and not (self.pending and "pan" in self.pending):
            x, y, _ = motion["pose"]
            self.side_heard[self.pan_side] = (side, x, y)

    def _remembered_ahead(self, guard: str, motion: dict, hear: bool = True, near: float = NEAR) -> float | None:
        """How far ahead a thing lies that the guarding sensor heard earlier and that is in the rover's
        way, though the sensor's narrow cone no longer hears it (nlgraph/sim/echoes.py). The memory
        lasts while the rover drives on that way, stops and turns in place included (a turn sweeps
        the cone over what is around: its pings rub out each other's arcs where nothing stands):
        what it heard before a drive the other way is forgotten, because the arcs hold points where
        nothing may be that only a later ping from the same way can rub out."""
        x, y, heading = motion["pose"]
        facing = heading if guard == "forward_distance" else heading + 180.0
        a = math.radians(facing)
        sx, sy = x + SENSOR_OFFSET * math.cos(a), y + SENSOR_OFFSET * math.sin(a)
        memory = self.echoes[guard]
        if hear:
            memory.hear(sx, sy, facing, float(self.live[guard]), motion["odometer"], near)
        return memory.ahead(sx, sy, facing)

    def _safety_stop(self, guard: str, distance: float, remembered: bool = False) -> None:
        self.safety_stops += 1
        sensor = {"forward_distance": "front", "back_distance": "back"}.get(guard, guard)
        detail: dict[str, object] = {"sensor": sensor, "distance_in": round(float(distance), 2)}
        if remembered:
            detail["remembered"] = True  # heard earlier, out of the cone now
        self._finish(Outcome.SAFETY_STOP, detail)

    def lost(self, what: str) -> None:
        """A node or a sensor stream went silent (the watchdog on real ROS): stop the rover."""
        if self.outcome is None:
            self._finish(Outcome.WATCHDOG_STOP, {"lost": what})

    def _finish(self, outcome: Outcome, detail: dict | None = None) -> None:
        self.outcome = outcome
        detail = detail or {}
        self.events.append(Event(self.now, "safety_stop" if outcome == Outcome.SAFETY_STOP else "finished",
                                 self.pc, detail))
        # the outcome rides along, so whoever sums up a run on real ROS hears how it ended
        self.port.publish("status", {"status": "system_stop", "outcome": str(outcome), "inst": self.pc,
                                     "t": self.now, "detail": detail, "executed": self.executed,
                                     "safety_stops": self.safety_stops})

    # ---- execution
    def value(self, name):
        if isinstance(name, bool) or not isinstance(name, str):
            return name
        if name in BROADCAST:
            remembered = self.remembered.get(name)
            if remembered is not None and remembered < self.live[name] - LOST_MARGIN:
                # the nearest thing in the rover's way: the cone, narrower than the rover for its first
                # 27 in, loses a ball just off the path that it heard from afar (a veer turns it 8° off
                # too), and `while the forward distance is greater than 20 inches` drove into it
                self.echo_read = (self.pc, self.now, remembered, float(self.live[name]))
                self.echo_reads += 1
                return max(SENSOR_RANGE[0], remembered)  # a distance reads 1-160 in, as the verifier's model has it
            return self.live[name]
        if name.startswith(TIMER_PREFIX):
            return name[len(TIMER_PREFIX):].isdigit() and int(name[len(TIMER_PREFIX):]) in self.expired
        if name == "speed":
            return self.port.call("get_movement_data", {})["speed_setting"]
        return self.variables.get(name, 0.0)

    def _compare(self, p: dict) -> bool:
        return compare(self.value(p["param_1"]), p["equality"], self.value(p["param_2"]))

    def _test(self, ins: InstructionLike) -> bool:
        return evaluate(ins["parameters"], self._compare)

    def _go(self, target: int) -> bool:
        """Move to `target`; True when that jumps back (a loop's next pass waits for the next tick)."""
        self.events.append(Event(self.now, "end", self.pc, {}))
        back = 0 <= target <= self.pc
        self.pc = target
        return back

    def tick(self, now: float) -> None:
        self.now = now
        if self.outcome is not None:
            return
        if self.pending is not None:
            if not all(self.pending.values()):
                return
            ins = self.instructions[self.pc]
            self.pending = None
            if ins.get("movement", {}).get("then_stop"):
                # through the arbiter, like the next instruction: on real middleware two publishers on
                # one topic keep no order between them, and a stop overtaken by the next turn stopped it
                self.port.publish("instruction", {"inst_count": self.pc, "movement": {"direction": "stop"}})
            if self._go(ins["inst_next"]):
                return
        for _ in range(MAX_PER_TICK):
            if self.pc == -1:
                self._finish(Outcome.COMPLETED)
                return
            ins = self.instructions[self.pc]
            kind = ins["inst_type"]
            params = ins["parameters"]
            if not self.events or self.events[-1].kind != "start" or self.events[-1].inst != self.pc:
                self.events.append(Event(now, "start", self.pc, {}))
                self.executed += 1
            if kind == "get":
                service = "get_movement_data" if params["node"] == "movement" else "get_ultrasonic_data"
                reply = self.port.call(service, {"param": params["get_param"]})
                self.variables[params["get_param"]] = reply["speed_setting"] if isinstance(reply, dict) else reply
                target = ins["inst_next"]
            elif kind == "set":
                value = self.value(params["value"])
                if params["node"] == "movement":
                    self.port.call("set_movement_data", {"set_param": params["set_param"], "value": value})
                else:
                    self.variables[params["set_param"]] = value
                target = ins["inst_next"]
            elif kind == "run":
                pan = ins.get("pan")
                if isinstance(pan, dict) and "direction" in pan:
                    side = {"left": 1, "right": -1}.get(pan["direction"], 0)
                    if side != self.pan_side:  # (a follow turns the head to its side on every pass)
                        self.alignment.reset()
                    self.pan_side = side
                self.port.publish("instruction", ins)
                active = {k: False for k in awaited(params)}
                if active:
                    self.pending = active
                    return
                target = ins["inst_next"]
            elif kind == "check_fin":
                target = ins["inst_next"]
            elif kind == "loop_wait":
                if self._test(ins):
                    return  # the earlier actions keep running; test again next tick
                target = ins["inst_fail_next"]
            else:  # check, check_alt, loop
                target = ins["inst_next"] if self._test(ins) else ins["inst_fail_next"]
            if self._go(target):
                return

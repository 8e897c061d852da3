"""A counterexample replayed on the runtime (`nlgraph prove --replay`): the thesis's nodes (message
broker, arbiter, movement, pan, ultrasonic, timer) on the in-process bus, with scripted sensors
that read what the counterexample's ticks say, and a drive without walls that moves as commanded.
It shows whether the runtime meets the same fault, so a proof and the sim agree: a safety stop, a
side read with the pan head elsewhere, a test of a distance nothing measured, a cycle the runtime
goes round too (termination), or, for a `--ltl` property, the same instructions tick by tick.

Ticks line up by what the broker runs: the readings of the counterexample's tick k hold until the
broker has started the instructions of tick k + 1 (a turn or a pan takes the runtime many control
ticks, the model one or more); a tick in which the model only waited passes with one runtime
tick in which nothing new started. A reading is taken just under its interval's upper end: the
model does not know the broker's guard for turns in place (2.2 in at either end), so the farthest
value the counterexample allows is the one that meets no other fault first."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from nlgraph.conditions import comparisons
from nlgraph.instruction import InstructionLike
from nlgraph.kinds import Outcome
from nlgraph.sim.broker import MessageBroker
from nlgraph.sim.bus import Bus
from nlgraph.sim.loop import CONTROL_EVERY, DT
from nlgraph.sim.nodes import PAN_ANGLES, Arbiter, Movement, Pan, Timer, Ultrasonic
from nlgraph.sim.physics import RoverSpec
from nlgraph.verify.promela import STORED, TESTS
from nlgraph.verify.prove import Result

MAX_TICKS = 20_000  # runtime control ticks (400 s) before the replay gives up
LAPS = 3  # runs through a liveness counterexample's cycle that show the runtime going round too


def reading(interval: str) -> float:
    """A value inside an interval as a trail shows it: `20–28 in`, `160 in`, `-inf–5 in`."""
    text = interval.replace(" in", "")
    if "–" not in text:
        return float(text)
    low, high = text.split("–")
    lo = 1.0 if low == "-inf" else float(low)
    hi = 160.0 if high == "inf" else float(high)
    return hi - min(0.25, (hi - lo) / 4)


class _Head:
    def __init__(self) -> None:
        self.angle, self.tilt = 0.0, 0.0


class ScriptedRover:
    """The rover's drivers for a replay: sensors read the script; the drive moves as commanded
    (speed and turn rate at once, no walls); the IMU reports that heading."""

    def __init__(self) -> None:
        self.head = _Head()
        self.readings = {"front": 160.0, "back": 160.0, "pan": 160.0}
        self.speed, self.rate, self.heading = 0.0, 0.0, 90.0

    def ping_all(self) -> dict[str, float]:
        return dict(self.readings)

    def command(self, speed: float, turn_rate: float) -> None:
        self.speed, self.rate = speed, turn_rate

    def forward_velocity(self) -> float:
        return self.speed

    def odometry(self, dt: float) -> float:
        return abs(self.speed) * dt

    def imu(self) -> dict:
        return {"heading": self.heading, "yaw_rate": self.rate, "accel_forward": 0.0, "accel_left": 0.0}

    def advance(self, dt: float) -> None:
        self.heading += math.degrees(self.rate * dt)


@dataclass(frozen=True, slots=True)
class Replayed:
    agrees: bool
    summary: str  # what the runtime did, in words
    at: int | None = None  # the instruction where it met the fault


def replay(instructions: Sequence[InstructionLike], result: Result) -> Replayed:
    """Run the runtime nodes on `result`'s counterexample (any failed property with a trail)."""
    if result.status != "fails" or not result.trail:
        return Replayed(False, "only a failed property with a counterexample can be replayed")
    spec = RoverSpec()
    bus, rover = Bus(), ScriptedRover()
    Arbiter(bus.port("arbiter"))
    movement = Movement(bus.port("movement"), rover, spec)
    pan = Pan(bus.port("pan"), rover.head)
    ultrasonic = Ultrasonic(bus.port("ultrasonic"), rover)
    timer = Timer(bus.port("timer"))
    broker = MessageBroker(bus.port("message_broker"), instructions, spec.acceleration)
    camera = bus.port("ball_tracking")  # the camera as scripted: what the trail's tick says it sees
    ticks = result.trail  # ticks[0]: the readings at the start
    step = 0  # the trail tick whose readings hold now
    laps = 0  # times a liveness counterexample's cycle has been run through
    started: list[int] = []  # instructions the broker started since the last step
    dt = CONTROL_EVERY * DT
    for n in range(MAX_TICKS):
        now = n * dt
        rover.advance(dt)
        tick = ticks[step]
        if tick.front:  # a last, unfinished tick has no readings: the last ones hold
            rover.readings = {"front": reading(tick.front), "back": reading(tick.back), "pan": reading(tick.pan)}
            camera.publish("sensors", {"sensor": "ball", "seen": tick.ball, "x": 0.0, "area": 0.0})
        ultrasonic.ping()
        timer.update(now)
        bus.spin()
        before = len(broker.events)
        broker.tick(now)
        bus.spin()
        new = [e.inst for e in broker.events[before:] if e.kind == "start"]
        fault = _fault(instructions, result, new, broker, rover)
        if fault is not None:
            return fault
        pan.update(dt)
        movement.update(dt)
        bus.spin()
        started += new
        # the next trail tick begins once the broker ran its instructions (or, for a tick in
        # which the model only waited, after a runtime tick that started nothing); a liveness
        # counterexample goes on from the start of its cycle, with the instructions of the cycle
        following = step + 1 if step + 1 < len(ticks) else result.cycle_from
        if following is not None:
            wanted = [i for i in ticks[following].instructions if following > step or i in result.cycle]
            if (not wanted and not new) or (wanted and _contains(started, wanted)):
                laps += following <= step
                step, started = following, []
        if result.prop == "ltl" and result.cycle_from is None and step == len(ticks) - 1:
            count = len(ticks) - 1
            return Replayed(True, f"the runtime ran the counterexample's {count} tick{'s' * (count != 1)}, starting the "
                            "same instructions in each", result.at)
        if laps >= LAPS:
            return Replayed(True, f"the runtime went round the counterexample's cycle (instructions "
                            f"{', '.join(map(str, sorted(set(result.cycle))))}) {LAPS} times in {now:.1f} s without "
                            "ending", result.at)
        if broker.outcome == Outcome.SAFETY_STOP:
            stop = next(e for e in broker.events if e.kind == "safety_stop")
            # a run that does not end by itself may end by the safety stop: the same fault, seen from the runtime
            ended = " — only that ended the run: the program did not end by itself" if result.prop == "termination" else ""
            return Replayed(result.prop in ("safety", "termination"), f"the runtime's broker made a safety stop at "
                            f"instruction {stop.inst} ({stop.detail.get('sensor')} sensor read "
                            f"{stop.detail.get('distance_in')} in){ended}", stop.inst)
        if broker.outcome is not None:
            return Replayed(False, f"the runtime ran the program to its end ({broker.outcome}) without the fault")
    return Replayed(False, "the runtime did not meet the fault while following the counterexample")


def _fault(instructions: Sequence[InstructionLike], result: Result, new: list[int], broker: MessageBroker,
           rover: ScriptedRover) -> Replayed | None:
    """The pan and measured faults, as the runtime meets them in the instructions it just started."""
    for inst in new:
        ins = instructions[inst]
        if result.prop == "pan":
            side = str(ins["parameters"].get("get_param", "")).split("_")[0]
            if ins["inst_type"] == "get" and side in ("left", "right") and \
                    abs(rover.head.angle - PAN_ANGLES[side]) > 1.0:
                return Replayed(True, f"the runtime's pan head faced {rover.head.angle:g}° when instruction "
                                f"{inst} read the {side} distance", inst)
        elif result.prop == "measured" and ins["inst_type"] in TESTS:
            unset = [name for c in comparisons(ins["parameters"]) for name in (c["param_1"], c["param_2"])
                     if isinstance(name, str) and name in STORED and name not in broker.variables]
            if unset:
                return Replayed(True, f"the runtime's broker tested the {unset[0].replace('_', ' ')} at instruction "
                                f"{inst} before anything measured it (it read 0 in)", inst)
    return None


def _contains(run: list[int], wanted: list[int]) -> bool:
    """Whether `wanted` appears in order within `run`."""
    it = iter(run)
    return all(any(x == w for x in it) for w in wanted)

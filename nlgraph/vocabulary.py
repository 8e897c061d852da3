"""The one description of every variable a mission can name: who owns it, whether it is live
(published by a sensor all the time) or stored (kept by the broker after a GET/SET), its unit and
its range. The compiler, the verifier and the broker all read it from here."""

from __future__ import annotations

from dataclasses import dataclass

SENSOR_RANGE = (1.0, 160.0)  # inches, the ultrasonic sensors (DESIGN.md §3)
MAX_TURNING_RADIUS = 1000.0  # inches: `--turning-radius`, a mission's `# turning-radius:` line
TIMER_PREFIX = "timer_"  # timer_N: the timer started by instruction N has run out (our extension)
TOP_SPEED = 24.0  # inches per second at speed 100 (the sim's rover, the model checker's)
DEFAULT_SPEED = 50.0  # percent: the movement node's speed setting before any `set the speed to …`
# the sonar pings every 60 ms (nlgraph/sim/loop.py: PING_EVERY × DT), so at top speed a new reading
# ahead is at most this much nearer than the one before (tested against the sim's constants)
DRIVE_PER_TICK = round(TOP_SPEED * 0.06, 3)


@dataclass(frozen=True, slots=True)
class Variable:
    name: str
    owner: str  # the node a GET or SET of it goes to
    live: bool  # published continuously, so reading it needs no GET first
    unit: str | None  # in, percent, or None for true/false
    measurable: bool  # `get the …` reads it from a sensor or node
    settable: bool  # `set the … to …`
    default: float | bool | None = None  # the broker's value before anything stores one


VARIABLES = {v.name: v for v in (
    Variable("left_distance", "ultrasonic", False, "in", True, False),
    Variable("right_distance", "ultrasonic", False, "in", True, False),
    Variable("forward_distance", "ultrasonic", True, "in", True, False, 160.0),
    Variable("back_distance", "ultrasonic", True, "in", True, False, 160.0),
    Variable("measurement_value", "message_broker", False, "in", False, True, 20.0),
    Variable("speed", "movement", True, "percent", True, True),
    Variable("ball_seen", "ball_tracking", True, None, False, False, False),
)}

DISTANCES = frozenset(n for n, v in VARIABLES.items() if v.unit == "in")
SENSED_DISTANCES = DISTANCES - {"measurement_value"}
MEASURABLE = frozenset(n for n, v in VARIABLES.items() if v.measurable)
SETTABLE = frozenset(n for n, v in VARIABLES.items() if v.settable)
# what the broker receives on `sensors` without asking (speed is asked of the movement node)
BROADCAST = frozenset({"forward_distance", "back_distance", "ball_seen"})


def is_live(name: str) -> bool:
    """Readable at any time without a GET: a published reading, or a timer's state."""
    variable = VARIABLES.get(name)
    return (variable is not None and variable.live) or name.startswith(TIMER_PREFIX)


def owner(name: str) -> str:
    variable = VARIABLES.get(name)
    return variable.owner if variable else "message_broker"


def has_default(name: str) -> bool:
    """The broker holds a value for it before anything stores one (the measurement value: 20 in)."""
    variable = VARIABLES.get(name)
    return variable is not None and variable.default is not None

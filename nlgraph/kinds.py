"""The closed sets of names the project passes around, as enums that are also the strings the
instruction format, the JSON outputs and the docs use (`Outcome.COMPLETED == "completed"`)."""

from __future__ import annotations

from enum import Enum


class Name(str, Enum):
    """An enum member that prints, formats and serialises as its string value."""

    def __str__(self) -> str:
        return self.value

    def __format__(self, spec: str) -> str:
        return str.__format__(self.value, spec)


class Severity(Name):
    ERROR = "error"
    WARNING = "warning"


class Outcome(Name):
    """How a simulated run ended (docs/sim.md, `run --format json`)."""

    COMPLETED = "completed"  # the program reached END
    SAFETY_STOP = "safety_stop"  # the broker stopped the rover before a contact
    COLLISION = "collision"  # the rover touched something
    TIMEOUT = "timeout"  # --max-time ran out first
    WATCHDOG_STOP = "watchdog_stop"  # on real ROS: a node or the sensor data went silent (docs/ros.md)


class InstType(Name):
    """The thesis's eight instruction types (Chapter 3)."""

    GET = "get"
    SET = "set"
    RUN = "run"
    CHECK = "check"
    CHECK_ALT = "check_alt"
    CHECK_FIN = "check_fin"
    LOOP = "loop"
    LOOP_WAIT = "loop_wait"


# The thesis's seven ROS nodes (section 5.3), as `nlgraph node` and the ROS launcher name them.
NODES = ("message_broker", "arbiter", "movement", "pan", "ultrasonic", "timer", "ball_tracking")

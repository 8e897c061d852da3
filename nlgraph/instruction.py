"""The thesis's instruction format (Chapter 3; docs/instructions.md) as types: what the compiler
emits, `nlgraph compile` writes and the simulator runs. An array from anywhere else is read as
`InstructionLike` (any mapping) until the verifier has checked its fields (rule V101)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypedDict


class SourceRef(TypedDict, total=False):
    """Where in the mission an instruction came from (our addition to the thesis's format)."""

    line: int
    column: int
    end_line: int
    end_column: int
    text: str
    macro: str  # the macro whose template produced it


class _Fields(TypedDict):
    tier: int
    inst_type: str  # an InstType value
    inst_count: int  # its position in the array
    inst_next: int  # -1 is END
    inst_fail_next: int  # where a failed test goes; basic instructions copy inst_next
    parameters: dict[str, Any]  # `count` always; the rest depends on inst_type (docs/instructions.md)


class Instruction(_Fields, total=False):
    """One instruction. A run sends data to the nodes it names in `parameters`."""

    movement: dict[str, Any]
    pan: dict[str, Any]
    timer: dict[str, Any]
    source: SourceRef


InstructionLike = Mapping[str, Any]  # an instruction not yet verified, e.g. read from a JSON file


def awaited(parameters: Mapping[str, Any]) -> list[str]:
    """What a RUN waits for before the next instruction: its parameters marked active."""
    return [k for k, v in parameters.items() if k != "count" and isinstance(v, dict) and v.get("status") == "active"]


def stops_by_itself(movement: Mapping[str, Any]) -> bool:
    """A motion with an end of its own: a distance, an angle or a time (`then_stop`)."""
    return any(k in movement for k in ("angle", "distance", "then_stop"))


def source_of(ins: InstructionLike) -> Mapping[str, Any]:
    """Where the instruction came from (line, column, text, macro), or {} when it says nothing
    usable: an array edited by hand may give `source` any JSON value."""
    source = ins.get("source")
    return source if isinstance(source, dict) else {}


def starts_timer(ins: InstructionLike) -> bool:
    """A RUN that starts a timer without waiting for it (`for 5 seconds, …`): `timer_N` runs on."""
    params = ins["parameters"]
    return (isinstance(ins.get("timer"), dict) and isinstance(params.get("timer"), dict)
            and params["timer"].get("status") == "inactive")

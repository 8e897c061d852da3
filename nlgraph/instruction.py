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

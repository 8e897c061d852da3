"""Instruction dicts → control-flow graph (networkx MultiDiGraph; true and false edges kept apart)."""

from __future__ import annotations

from collections.abc import Sequence
import json
from collections import deque
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

from nlgraph.instruction import InstructionLike, source_of
from nlgraph.diagnostics import NO_SPAN, Diagnostic, Source, Span, fail
from nlgraph.kinds import InstType

if TYPE_CHECKING:
    import networkx as nx

END = "END"
CONDITIONAL = {InstType.CHECK, InstType.CHECK_ALT, InstType.LOOP, InstType.LOOP_WAIT}
BASIC = {InstType.GET, InstType.SET, InstType.RUN, InstType.CHECK_FIN}
TYPES = CONDITIONAL | BASIC
Edges = list[list[tuple[int, str]]]  # by position: (target, kind) pairs, END = -1


def inst_type(instruction) -> str | None:
    """The instruction's type if it is a name (hand-written arrays may hold anything)."""
    kind = instruction.get("inst_type") if isinstance(instruction, dict) else None
    return kind if isinstance(kind, str) else None


def edges(instruction: InstructionLike) -> list[tuple[object, str]]:
    """(target, kind) pairs: kind is "true"/"false" for conditionals, "next" otherwise; -1 → END."""
    def target(value):
        return END if value == -1 else value

    if inst_type(instruction) in CONDITIONAL:
        return [(target(instruction.get("inst_next")), "true"), (target(instruction.get("inst_fail_next")), "false")]
    return [(target(instruction.get("inst_next")), "next")]


def successor_lists(instructions: Sequence[InstructionLike]) -> Edges:
    """Adjacency by position (END = -1), for the checks, which must be fast on large graphs."""
    n = len(instructions)
    result: Edges = []
    for instruction in instructions:
        nxt, conditional = instruction.get("inst_next"), inst_type(instruction) in CONDITIONAL
        out = [(nxt, "true" if conditional else "next")] if type(nxt) is int and -1 <= nxt < n else []
        if conditional:
            fail = instruction.get("inst_fail_next")
            if type(fail) is int and -1 <= fail < n:
                out.append((fail, "false"))
        result.append(out)
    return result


@dataclass
class ProgramGraph:
    """The instruction array as every check reads it: successor and predecessor lists by position
    (END = -1), what is reachable, and where each instruction came from. `build_cfg`'s networkx
    graph is the reference these lists are tested against; building it alone for 100k instructions
    takes longer than the verifier's whole budget (docs/verify.md), so the checks do not use it."""

    instructions: Sequence[InstructionLike]
    spans: list[Span] | None = None

    @cached_property
    def succ(self) -> Edges:
        return successor_lists(self.instructions)

    @cached_property
    def preds(self) -> Edges:
        preds: Edges = [[] for _ in self.instructions]
        for source, out in enumerate(self.succ):
            for target, kind in out:
                if target >= 0:
                    preds[target].append((source, kind))
        return preds

    @cached_property
    def ends(self) -> list[int]:
        """Instructions with an edge to END."""
        return [i for i, out in enumerate(self.succ) if any(t < 0 for t, _ in out)]

    @cached_property
    def reachable(self) -> set[int]:
        """Instructions some path from instruction 0 reaches."""
        return closure([0], self.succ)

    def span(self, index: int) -> Span:
        return instruction_span(self.instructions[index], self.spans[index] if self.spans else NO_SPAN)

    def tier(self, index: int) -> int:
        return self.instructions[index]["tier"]

    def kind(self, index: int) -> str:
        return self.instructions[index]["inst_type"]

    @cached_property
    def kinds(self) -> list[str]:
        """Every instruction's `inst_type`, for the rules that read them all (fields checked first)."""
        return [ins["inst_type"] for ins in self.instructions]

    @cached_property
    def _bodies(self) -> dict[tuple[int, int], list[int]]:
        return {}

    def body(self, header: int, start: int | None = None) -> list[int]:
        """`loop_body`, found once per header and start: four rules read each loop's."""
        key = (header, self.instructions[header]["inst_next"] if start is None else start)
        found = self._bodies.get(key)
        if found is None:
            found = self._bodies[key] = loop_body(header, self.instructions, self.succ, key[1])
        return found


def closure(starts, adjacency: Edges) -> set[int]:
    """Every instruction reachable from `starts` (included) along `adjacency` (successor lists
    for what can be reached, predecessor lists for what can reach them); END is not a node."""
    seen = set(starts)
    queue = deque(starts)
    while queue:
        node = queue.popleft()
        for other, _ in adjacency[node]:
            if other >= 0 and other not in seen:
                seen.add(other)
                queue.append(other)
    return seen


def build_cfg(instructions: Sequence[InstructionLike]) -> nx.MultiDiGraph:
    """Nodes are inst_counts plus END; each edge has `kind` true/false/next."""
    import networkx as nx  # only for callers that want the graph object: the checks read successor lists

    graph = nx.MultiDiGraph()
    graph.add_node(END, inst_type="end")
    for index, instruction in enumerate(instructions):
        graph.add_node(index, **{k: v for k, v in instruction.items() if k != "inst_count"})
    for index, instruction in enumerate(instructions):
        for target, kind in edges(instruction):
            if target == END or target in graph:
                graph.add_edge(index, target, kind=kind)
    return graph


def instruction_span(instruction: InstructionLike, fallback: Span) -> Span:
    source = source_of(instruction) if isinstance(instruction, dict) else {}
    if isinstance(source.get("line"), int) and isinstance(source.get("column"), int):
        line, column = source["line"], source["column"]
        end_line, end_column = source.get("end_line"), source.get("end_column")
        return Span(0, 0, line, column, end_line if isinstance(end_line, int) else line,
                    end_column if isinstance(end_column, int) else column + 1)
    return fallback


def parse_instruction_json(text: str, source: Source) -> tuple[list[dict] | None, list[Diagnostic]]:
    """A JSON instruction array and where each element starts in the text (for diagnostics)."""
    decoder = json.JSONDecoder()
    try:
        data = json.loads(text)
    except json.JSONDecodeError as exc:
        span = source.span(exc.pos, exc.pos + 1)
        return None, [fail("E003", f"not valid JSON: {exc.msg}", span, "an instruction file is a JSON array of objects")]
    except RecursionError:
        return None, [fail("E003", "the JSON is nested too deeply to read", source.span(0, 1),
                           "an instruction file is a flat array of instruction objects")]
    except ValueError as exc:  # e.g. an integer of thousands of digits
        return None, [fail("E003", f"the JSON has a value that cannot be read ({exc.__class__.__name__}: a number "
                           "with too many digits?)", source.span(0, 1), "numbers in instructions are small")]
    if not isinstance(data, list):
        return None, [fail("E003", "the instruction file must be a JSON array", source.span(0, 1),
                           "write `[ {\"tier\": 0, \"inst_type\": \"run\", ...}, ... ]`")]
    spans = []
    position = text.index("[") + 1
    for _ in data:
        while text[position] in " \t\r\n,":
            position += 1
        _, end = decoder.raw_decode(text, position)
        spans.append(source.span(position, position + 1))
        position = end
    instructions = []
    diagnostics = []
    for element, span in zip(data, spans, strict=True):
        if not isinstance(element, dict):
            diagnostics.append(fail("V101", "each instruction must be a JSON object", span,
                                    "write the instruction as `{\"tier\": …, \"inst_type\": …}`"))
            element = {}
        element = dict(element)
        element.setdefault("source", {**span.to_json()})
        instructions.append(element)
    return instructions, diagnostics


def loop_body(header: int, instructions, succ, start: int | None = None) -> list[int]:
    """The instructions of a loop's (or a check's) body: reached from its true edge (or from
    `start`) without passing the header, deeper than the header's tier."""
    tier = instructions[header]["tier"]
    start = instructions[header]["inst_next"] if start is None else start
    if start < 0:
        return []
    seen = {start}
    order = [start]
    queue = deque([start])
    while queue:
        node = queue.popleft()
        for target, _ in succ[node]:
            if target >= 0 and target != header and target not in seen and instructions[target]["tier"] > tier:
                seen.add(target)
                order.append(target)
                queue.append(target)
    return sorted(order)

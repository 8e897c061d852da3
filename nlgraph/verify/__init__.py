"""Verification of instruction graphs: structure (errors) first, then semantics (data flow).
Every check is a rule (`RULES`), documented in docs/verify.md."""

from __future__ import annotations

from collections.abc import Sequence
from nlgraph.instruction import InstructionLike
from nlgraph.diagnostics import Diagnostic, Source, Span, has_errors
from nlgraph.gcpause import paused_gc
from nlgraph.verify.cfg import ProgramGraph
from nlgraph.verify.semantics import SEMANTIC_RULES, check_semantics
from nlgraph.verify.structure import FIELD_RULES, GRAPH_RULES, check_structure

RULES = FIELD_RULES + GRAPH_RULES + SEMANTIC_RULES


@paused_gc
def verify_instructions(instructions: Sequence[InstructionLike], source: Source | None = None,
                        spans: list[Span] | None = None) -> list[Diagnostic]:
    """Every finding about the graph; semantic checks run only on a structurally sound graph."""
    graph = ProgramGraph(instructions, spans)
    diagnostics = check_structure(graph)
    if has_errors(diagnostics):
        return diagnostics
    return diagnostics + check_semantics(graph)

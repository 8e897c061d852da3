"""Verification of instruction graphs: structure (errors) first, then semantics (data flow)."""

from __future__ import annotations

from nlgraph.diagnostics import Diagnostic, Source, has_errors
from nlgraph.gcpause import paused_gc
from nlgraph.verify.cfg import successor_lists
from nlgraph.verify.semantics import check_semantics
from nlgraph.verify.structure import check_structure


@paused_gc
def verify_instructions(instructions: list[dict], source: Source | None = None, spans=None) -> list[Diagnostic]:
    """Every finding about the graph; semantic checks run only on a structurally sound graph."""
    succ = successor_lists(instructions)
    diagnostics = check_structure(instructions, spans, succ)
    if has_errors(diagnostics):
        return diagnostics
    return diagnostics + check_semantics(instructions, spans, succ)

"""A verifier check is a rule: the code it reports, its severity, one line saying what it checks
(docs/verify.md's tables are tested against these), and a function that yields its findings as
(instruction index, diagnostic) pairs."""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import Any

from nlgraph.diagnostics import Diagnostic
from nlgraph.kinds import Severity

Findings = Iterable[tuple[int, Diagnostic]]


@dataclass(frozen=True, slots=True)
class Rule:
    code: str
    severity: Severity
    summary: str
    check: Callable[[Any], Findings]


def rule(code: str, severity: Severity, summary: str) -> Callable[[Callable[[Any], Findings]], Rule]:
    """Decorator: the function becomes the check of a rule with this code."""
    def make(check: Callable[[Any], Findings]) -> Rule:
        return Rule(code, severity, summary, check)
    return make


def run_rules(rules: Iterable[Rule], subject: Any, by_instruction: bool) -> list[Diagnostic]:
    """Every rule's findings: in rule order, or (`by_instruction`) sorted by instruction, each
    instruction's findings in rule order, so one sentence's problems are read together. A finding
    the same in every word as one before it (two instructions of one sentence, as a wait that
    measures first and again as it waits) is shown once."""
    found = [(index, position, diagnostic) for position, each in enumerate(rules)
             for index, diagnostic in each.check(subject)]
    if by_instruction:
        found.sort(key=lambda item: (item[0], item[1]))
    return list(dict.fromkeys(diagnostic for _, _, diagnostic in found))

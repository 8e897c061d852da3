"""Conditions in the instruction format: the thesis's one comparison, and our `all`/`any` extension.

A check, check_alt, loop or loop_wait tests `param_1 <equality> param_2` (thesis Chapter 3). A
condition joined with `and`/`or` is written instead as `"all": [...]` or `"any": [...]` of such
comparisons (or of further `all`/`any` objects) in the same `parameters` object — the fewest new
fields that let the verifier, the model checker and the broker read a compound test whole
(docs/instructions.md). These helpers are the only code that knows the shape.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

COMPOUND = ("all", "any")
MAX_DEPTH = 32


def compound_kind(params: dict) -> str | None:
    """`all` or `any` when the condition is compound, else None."""
    for kind in COMPOUND:
        if kind in params:
            return kind
    return None


def comparisons(params: dict) -> Iterator[dict]:
    """Every simple comparison of a condition, left to right."""
    stack = [params]
    while stack:
        current = stack.pop()
        kind = compound_kind(current)
        if kind is None:
            yield current
        else:
            parts = current[kind]
            stack.extend(p for p in reversed(parts) if isinstance(p, dict))


def evaluate(params: dict, test: Callable[[dict], bool]) -> bool:
    """The truth of a condition, given how to test one comparison (short-circuit, like a compiler's
    chain of checks)."""
    kind = compound_kind(params)
    if kind is None:
        return test(params)
    parts = params[kind]
    if kind == "all":
        return all(evaluate(p, test) for p in parts)
    return any(evaluate(p, test) for p in parts)


def describe(params: dict, show: Callable[[dict], str]) -> str:
    """The condition as text, with parentheses where `or` sits inside `and`."""
    kind = compound_kind(params)
    if kind is None:
        return show(params)
    words = []
    for part in params[kind]:
        text = describe(part, show)
        if kind == "all" and compound_kind(part) == "any":
            text = f"({text})"
        words.append(text)
    return (" and " if kind == "all" else " or ").join(words)


def shape_problems(params: dict, check_comparison: Callable[[dict], list[str]]) -> list[str]:
    """What is wrong with a condition's shape (empty when nothing), without recursion limits
    being a risk: nesting deeper than MAX_DEPTH is itself a problem."""
    problems: list[str] = []
    stack = [(params, 0)]
    while stack:
        current, depth = stack.pop()
        kind = compound_kind(current)
        if kind is None:
            problems.extend(check_comparison(current))
            continue
        parts = current[kind]
        if depth >= MAX_DEPTH:
            problems.append(f"conditions are nested more than {MAX_DEPTH} deep")
            continue
        if not isinstance(parts, list) or len(parts) < 2 or not all(isinstance(p, dict) for p in parts):
            problems.append(f"`{kind}` must be a list of at least two conditions (objects)")
            continue
        stack.extend((p, depth + 1) for p in parts)
    return problems

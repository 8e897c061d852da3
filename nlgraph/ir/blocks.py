"""Sentences' items → nested statements: the conditional and continuation rules of thesis §4.2.1.

A conditional head opens a block whose body runs to the end of its sentence. The next sentence
continues the innermost open block when it is a continuation — it starts with `otherwise` (a new
branch of the innermost `if`) or `also` (more of the current body); any other sentence, or a new
paragraph, ends every open block (the thesis's "end" delimiter).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from nlgraph.diagnostics import Diagnostic, Span, fail
from nlgraph.ir import nodes as ir
from nlgraph.ir.build import Head, Item, Sep

MOTIONS = (ir.Move, ir.Turn, ir.Veer)


@dataclass(frozen=True, slots=True)
class ParsedSentence:
    items: tuple[Item, ...]
    also: bool
    paragraph: int
    span: Span


@dataclass(slots=True)
class _Frame:
    head: Head
    branches: list[tuple[Head, list]] = field(default_factory=list)

    @property
    def body(self) -> list:
        return self.branches[-1][1]

    @property
    def is_if(self) -> bool:
        return self.head.kind == "if"

    @property
    def has_else(self) -> bool:
        return self.branches[-1][0].kind == "else"


def _merge(a: Span, b: Span) -> Span:
    return Span(a.start, b.end, a.line, a.column, b.end_line, b.end_column)


class _Assembler:
    def __init__(self):
        self.root: list = []
        self.stack: list[_Frame] = []
        self.errors: list[Diagnostic] = []

    def body(self) -> list:
        return self.stack[-1].body if self.stack else self.root

    def close(self, depth: int = 0) -> None:
        while len(self.stack) > depth:
            frame = self.stack.pop()
            statement = self._finish(frame)
            if statement is not None:
                self.body().append(statement)

    def _finish(self, frame: _Frame):
        for head, body in frame.branches:
            if not body:
                self.errors.append(fail(
                    "E203", f"missing information: `{_describe(head)}` has no action to run", head.span,
                    "put the actions after a comma in the same sentence, e.g. `if …, turn the car left`"))
        if any(not body for _, body in frame.branches):
            return None
        last = frame.branches[-1][1][-1]
        span = _merge(frame.head.span, getattr(last, "span", frame.head.span))
        if frame.is_if:
            branches = tuple(ir.Branch(h.condition, tuple(b), h.span) for h, b in frame.branches)
            return ir.If(branches, span=span)
        condition = frame.head.condition
        if frame.head.kind == "until":
            condition = ir.negate(condition)
        return ir.Loop(condition, tuple(frame.branches[0][1]), span=span)

    def innermost_if(self) -> int | None:
        for depth in range(len(self.stack) - 1, -1, -1):
            if self.stack[depth].is_if:
                return depth
        return None

    def alternative(self, head: Head) -> None:
        depth = self.innermost_if()
        if depth is None:
            self.errors.append(fail("E210", f"`{_describe(head)}` has no `if` before it", head.span,
                                    "start the choice with `if …`, e.g. `if the car can turn left, turn the car left`"))
            return
        self.close(depth + 1)
        frame = self.stack[depth]
        if frame.has_else:
            what = "`otherwise if`" if head.kind == "elif" else "a second `otherwise`"
            self.errors.append(fail("E211", f"{what} after `otherwise`: the last `otherwise` must end the choice",
                                    head.span, "move the `otherwise` sentence to the end of the choice"))
            return
        frame.branches.append((head, []))

    def sentence(self, sentence: ParsedSentence) -> None:
        items = list(sentence.items)
        first = items[0] if items else None
        continues = sentence.also or (isinstance(first, Head) and first.kind in ("else", "elif"))
        if not continues:
            self.close()
        actions_here: list = []  # actions this sentence added at the current level
        previous = None
        for item in items:
            if isinstance(item, Sep):
                previous = item
                continue
            after_action = previous is not None and not isinstance(previous, (Sep, Head))
            previous = item
            if not isinstance(item, Head):
                self.body().append(item)
                actions_here.append(item)
                continue
            if item.kind in ("else", "elif"):
                self.alternative(item)
                actions_here = []
            elif item.kind == "when" or (after_action and item.kind in ("until", "while")):
                # "A until C" / "A when C" (no comma): a wait attached to A; what follows a
                # comma goes on at the same level. "A, while C, B" nests B in a loop instead.
                self.wait(item, actions_here, trailing=after_action)
            else:
                self.stack.append(_Frame(item, [(item, [])]))
                actions_here = []

    def wait(self, head: Head, actions_here: list, trailing: bool) -> None:
        """`when C, A` waits for C, then does A; `A until C` does A, waits for C, then stops."""
        body = self.body()
        waiting = ir.WaitWhile(ir.negate(head.condition) if head.kind in ("when", "until") else head.condition,
                               span=head.span)
        if head.kind == "when" and trailing:
            moved = body.pop()  # "stop when C": the action comes after the wait
            body.extend([waiting, moved])
            return
        body.append(waiting)
        if trailing and any(isinstance(a, MOTIONS) for a in actions_here):
            body.append(ir.Stop(span=head.span))


def _describe(head: Head) -> str:
    return {"if": "if …", "elif": "otherwise if …", "else": "otherwise", "while": "while …",
            "until": "until …", "when": "when …"}[head.kind]


def blocks(sentences: list[ParsedSentence]) -> tuple[list[ir.Statement], list[Diagnostic]]:
    """Nest the sentences' items into statements; report misplaced `otherwise` and empty bodies."""
    assembler = _Assembler()
    paragraph = None
    for sentence in sentences:
        if paragraph is not None and sentence.paragraph != paragraph:
            assembler.close()
        paragraph = sentence.paragraph
        assembler.sentence(sentence)
    assembler.close()
    return assembler.root, assembler.errors

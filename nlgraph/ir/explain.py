"""IR → the canonical reading of each step of a mission: what will run, in plain words.

This is the user-facing proof that a sentence has exactly one reading (`nlgraph explain`). Each
top-level statement is one step: its source text, its reading (nested with indentation), and the
instructions it became. Pure: statements and instructions in, data out.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from nlgraph.instruction import InstructionLike
from nlgraph.diagnostics import Span
from nlgraph.grammar.sentences import unmarked
from nlgraph.ir import nodes as ir
from nlgraph.ir.expand import measures, navigates, remeasured, standalone

OPS = {"less": "<", "greater": ">", "equal": "=", "not_equal": "≠", "less_equal": "≤", "greater_equal": "≥"}
UNITS = {"in": " in", "s": " s", "deg": "°", "percent": "%", None: ""}
INDENT = "    "


@dataclass(frozen=True, slots=True)
class Step:
    line: int
    column: int
    text: str
    reading: tuple[str, ...]  # lines, indented by nesting
    instructions: tuple[int, ...]


def _number(value: float) -> str:
    return f"{value:.4g}" if abs(value) < 1e4 else f"{value:.0f}"


def value(v: ir.Value) -> str:
    if isinstance(v, ir.Var):
        return "the " + v.name.replace("_", " ")
    return _number(v.value) + UNITS.get(v.unit, "")


def condition(c: ir.Condition, inner: bool = False) -> str:
    if isinstance(c, (ir.AllOf, ir.AnyOf)):
        word = " and " if isinstance(c, ir.AllOf) else " or "
        text = word.join(condition(t, inner=True) for t in c.terms)
        return f"({text})" if inner else text
    if isinstance(c, ir.Compare):
        return f"{value(c.left)} {OPS[c.op]} {value(c.right)}"
    if isinstance(c, ir.BallSeen):
        return "the camera sees the ball" if c.seen else "the camera does not see the ball"
    args = dict(c.args)
    text = {"can_turn": f"the car can turn {args.get('direction')}",
            "hit": f"the car is about to hit the wall {'behind' if args.get('direction') == 'backward' else 'ahead'}",
            "exists": f"there is a wall {args.get('direction')}"}.get(c.name, c.name)
    return (f"not ({text})" if c.negated else text) + f" [macro {c.name}]"


def _speed(a) -> str:
    return f" at {_number(a.speed)}% speed" if getattr(a, "speed", None) is not None else ""


def action(a: ir.Action) -> str:
    if isinstance(a, ir.Move):
        bound = f" {_number(a.inches)} in" if a.inches is not None else \
            f" for {_number(a.seconds)} s" if a.seconds is not None else " (until another motion or stop)"
        return f"move {a.direction}{bound}{_speed(a)}"
    if isinstance(a, ir.Turn):
        if a.continuous:
            bound = " (until stopped)"
        elif a.seconds is not None:
            bound = f" for {_number(a.seconds)} s"
        elif a.degrees is not None:
            bound = f" {_number(a.degrees)}°"
        else:
            bound = " 90° (the default angle)"
        return f"turn {a.direction}{bound}{_speed(a)}"
    if isinstance(a, ir.Veer):
        bound = f" for {_number(a.seconds)} s" if a.seconds is not None else " (until another motion or stop)"
        return f"veer {a.direction}{bound}{_speed(a)}"
    if isinstance(a, ir.Pan):
        return f"pan the camera {a.direction}"
    if isinstance(a, ir.Stop):
        return "stop" + (f" and stay stopped {_number(a.seconds)} s" if a.seconds is not None else "")
    if isinstance(a, ir.Wait):
        return f"wait {_number(a.seconds)} s"
    if isinstance(a, ir.Get):
        return f"measure {value(a.var)}"
    if isinstance(a, ir.SetVar):
        return f"set {value(a.var)} to {value(a.value)}"
    if isinstance(a, ir.UsePhrase):
        return f"{a.name} [the phrase defined in this mission]"
    if isinstance(a, ir.MacroAction):
        rule = f" ({dict(a.args).get('side', 'left')}-hand rule)" if a.name == "follow_maze" else ""
        holding = f", holding {value(a.setpoint)}" if a.setpoint is not None else ""
        return f"{macro_phrase(a)}{rule}{holding} [macro {a.name}]"
    raise TypeError(type(a).__name__)


def macro_phrase(a: ir.MacroAction) -> str:
    """The words that call the macro: `avoid the wall`, `follow the left wall`, `follow the maze`."""
    return {"avoid": "avoid the wall", "follow_wall": f"follow the {dict(a.args).get('side')} wall",
            "follow_maze": "follow the maze"}.get(a.name, a.name.replace("_", " "))


def reading(statement: ir.Statement, depth: int = 0, phrases: dict | None = None, looped: bool = False) -> list[str]:
    """The statement as indented lines; a use of a mission's phrase shows what it runs. `looped`:
    inside a loop, where a macro runs one step (alone it may repeat: its `standalone` sentence)."""
    pad = INDENT * depth
    if isinstance(statement, ir.UsePhrase) and phrases and statement.name in phrases:
        return [pad + action(statement) + ", which runs:"] + _sequence(phrases[statement.name].body, depth + 1,
                                                                       looped=looped)
    if isinstance(statement, ir.If):
        lines = [pad + line for line in _sequence(statement.prelude, 0, phrases, looped)]
        for k, branch in enumerate(statement.branches):
            head = "otherwise:" if branch.condition is None else \
                f"{'if' if k == 0 else 'otherwise if'} {condition(branch.condition)}:"
            lines.append(pad + head)
            lines.extend(_sequence(branch.body, depth + 1, phrases, looped))
        return lines
    if isinstance(statement, ir.Loop):
        return [pad + f"while {condition(statement.condition)}{_measuring(statement)}{_within(statement)}:"] + \
            _body(statement.condition, statement.body, depth + 1, phrases)
    if isinstance(statement, ir.Timed):
        return [pad + f"for {_number(statement.seconds)} s (checked between passes), again and again:"] + \
            _sequence(statement.body, depth + 1, phrases, True) + [pad + "then stop"]
    if isinstance(statement, ir.Repeat):
        return [pad + f"{statement.count} times:"] + _sequence(statement.body, depth + 1, phrases, looped)
    if isinstance(statement, ir.Define):  # read as a step: where it is used, the use's reading says more
        return [pad + f"define `{statement.name}` (runs only where it is used):"] + \
            _sequence(statement.body, depth + 1, phrases, True)
    if isinstance(statement, ir.WaitWhile):
        measured = _names(remeasured(statement.condition))
        return [pad + f"wait until {condition(ir.negate(statement.condition))}"
                + (f", measuring {measured} as it waits" if measured else "") + _within(statement)]
    if not ir.is_action(statement):
        raise TypeError(type(statement).__name__)
    repeated = standalone(statement) if isinstance(statement, ir.MacroAction) and not looped else None
    return [pad + action(statement) + (f" — on its own it runs as: {repeated}" if repeated else "")]


def _within(statement: ir.Loop | ir.WaitWhile) -> str:
    return "" if statement.within is None else f", for at most {_number(statement.within)} s (whichever comes first)"


def _names(names) -> str:
    return " and ".join("the " + name.replace("_", " ") for name in names)


def _measuring(loop: ir.Loop) -> str:
    """The loop's note for the stored values its test reads and its body never measures: the
    expander measures them before every test. A macro or phrase in the body may measure them
    itself, so it gets no note (the instructions listed below show the GETs)."""
    def opaque(statements) -> bool:
        return any(isinstance(s, (ir.MacroAction, ir.UsePhrase)) or opaque(getattr(s, "body", ()))
                   or (isinstance(s, ir.If) and any(opaque(b.body) for b in s.branches)) for s in statements)
    if opaque(loop.body):
        return ""
    names = _names(n for n in remeasured(loop.condition) if not measures(loop.body + loop.prelude, n))
    return f" (measuring {names} before each test)" if names else ""


def _body(test: ir.Condition, body, depth: int, phrases: dict | None) -> list[str]:
    """A loop's body; a macro step that finds its own way there says so."""
    lines = _sequence(body, depth, phrases, True)
    if navigates(test, body):
        lines[0] += " — finding its own way: round corners and into openings"
    return lines


def _sequence(statements, depth: int, phrases: dict | None = None, looped: bool = False) -> list[str]:
    return [line for s in statements for line in reading(s, depth, phrases, looped)]


def _position(data: dict, start: bool) -> tuple[int, int]:
    return (data.get("line", 0), data.get("column", 0)) if start else (data.get("end_line", 0), data.get("end_column", 0))


def explain(statements, instructions: Sequence[InstructionLike], text: str, sentences=()) -> list[Step]:
    """One step per sentence (or per group of sentences that one block spans: an `if` and its
    `otherwise`), with the reading of its statements and the instructions made from them."""
    phrases = {s.name: s for s in statements if isinstance(s, ir.Define)}
    groups: list[tuple[Span, list]] = []
    for statement in statements:
        span = _widen(statement.span, sentences)
        if groups and span.start < groups[-1][0].end:
            previous, members = groups[-1]
            groups[-1] = (_join(previous, span), members + [statement])
        else:
            groups.append((span, [statement]))
    steps = []
    for span, members in groups:
        first, last = (span.line, span.column), (span.end_line, span.end_column)
        owned = tuple(i for i, ins in enumerate(instructions)
                      if isinstance(ins.get("source"), dict)
                      and first <= _position(ins["source"], True) and _position(ins["source"], False) <= last)
        steps.append(Step(span.line, span.column, " ".join(unmarked(text[span.start:span.end]).split()),
                          tuple(line for s in members for line in reading(s, 0, phrases)), owned))
    return steps


def _join(a: Span, b: Span) -> Span:
    if b.end <= a.end:
        return a
    return a.to(b)


def _widen(span: Span, sentences) -> Span:
    """The span grown to the whole sentences it touches."""
    for sentence in sentences:
        if sentence.start <= span.start < sentence.end or sentence.start < span.end <= sentence.end:
            span = _join(sentence, span) if sentence.start <= span.start else _join(span, sentence)
    return span

"""Typed IR: frozen, slotted dataclasses, each carrying the Span of the words it came from.

`macro` names the macro whose expansion made a node (None for the user's own words).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TypeGuard

from nlgraph.diagnostics import NO_SPAN, Span

# ---- values and conditions


@dataclass(frozen=True, slots=True)
class Number:
    value: float
    unit: str | None  # "in", "s", "deg", "percent" or None
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class Var:
    name: str  # left_distance, right_distance, forward_distance, back_distance, measurement_value, speed
    span: Span = NO_SPAN


Value = Number | Var

NEGATED = {"less": "greater_equal", "greater": "less_equal", "equal": "not_equal",
           "less_equal": "greater", "greater_equal": "less", "not_equal": "equal"}


@dataclass(frozen=True, slots=True)
class Compare:
    """`left <op> right`; op is one of NEGATED's keys."""

    left: Var
    op: str
    right: Value
    span: Span = NO_SPAN
    implied: bool = False  # no comparison word was given ("is 30 inches from the wall")


@dataclass(frozen=True, slots=True)
class BallSeen:
    seen: bool  # the condition holds when ball_seen == seen
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class MacroCondition:
    """A condition the macro stage expands (can turn, hit, exists)."""

    name: str
    args: tuple[tuple[str, str], ...]
    negated: bool
    span: Span = NO_SPAN
    implied: bool = False  # the direction was not said ("there is a wall", "hit the wall": the way ahead)


@dataclass(frozen=True, slots=True)
class AllOf:
    """Every condition holds (`and`)."""

    terms: tuple[Condition, ...]
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class AnyOf:
    """At least one condition holds (`or`)."""

    terms: tuple[Condition, ...]
    span: Span = NO_SPAN


Condition = Compare | BallSeen | MacroCondition | AllOf | AnyOf


def leaves(condition: Condition | None) -> tuple[Condition, ...]:
    """The simple conditions inside `and`/`or` (the condition itself when it is simple)."""
    if condition is None:
        return ()
    if isinstance(condition, (AllOf, AnyOf)):
        return tuple(leaf for term in condition.terms for leaf in leaves(term))
    return (condition,)


def negate(condition: Condition) -> Condition:
    if isinstance(condition, AllOf):  # De Morgan
        return AnyOf(tuple(negate(t) for t in condition.terms), condition.span)
    if isinstance(condition, AnyOf):
        return AllOf(tuple(negate(t) for t in condition.terms), condition.span)
    if isinstance(condition, Compare):
        return Compare(condition.left, NEGATED[condition.op], condition.right, condition.span, condition.implied)
    if isinstance(condition, BallSeen):
        return BallSeen(not condition.seen, condition.span)
    return MacroCondition(condition.name, condition.args, not condition.negated, condition.span, condition.implied)


def hit_behind(condition: Condition) -> Condition:
    """`condition` with each unplaced `hit the wall` read as the wall behind: a backward drive can
    hit only what is behind it."""
    if isinstance(condition, (AllOf, AnyOf)):
        return dataclasses.replace(condition, terms=tuple(hit_behind(t) for t in condition.terms))
    if isinstance(condition, MacroCondition) and condition.name == "hit" and condition.implied:
        return dataclasses.replace(condition, args=(("direction", "backward"),))
    return condition


# ---- actions (basic instructions)


@dataclass(frozen=True, slots=True)
class Move:
    direction: str  # forward | backward
    seconds: float | None = None
    inches: float | None = None
    span: Span = NO_SPAN
    macro: str | None = None
    speed: float | None = None  # percent of top speed for this motion only ("slowly"); None: the set speed


@dataclass(frozen=True, slots=True)
class Turn:
    direction: str  # left | right | around
    degrees: float | None = None  # None: the default turn (90°), unless `continuous`
    seconds: float | None = None
    span: Span = NO_SPAN
    macro: str | None = None
    speed: float | None = None
    continuous: bool = False  # "turn left until …": keep turning until told to stop


@dataclass(frozen=True, slots=True)
class Veer:
    direction: str  # left | right: keep moving forward, bending gently to that side
    span: Span = NO_SPAN
    macro: str | None = None
    speed: float | None = None
    seconds: float | None = None  # "veer left for 3 seconds"; None: until the next motion


def goes_on(statement) -> bool:
    """A motion with no end of its own (`move forward`, `veer left`): it lasts until the next one."""
    return isinstance(statement, (Move, Veer)) and statement.seconds is None and getattr(statement, "inches", None) is None


@dataclass(frozen=True, slots=True)
class Pan:
    direction: str  # left | right | up | down | center
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class Stop:
    span: Span = NO_SPAN
    macro: str | None = None
    seconds: float | None = None  # "stop for 2 seconds": stay stopped that long before going on


@dataclass(frozen=True, slots=True)
class Wait:
    seconds: float
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class Get:
    var: Var
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class SetVar:
    var: Var
    value: Value
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class MacroAction:
    """An action the macro stage expands (avoid, follow_wall, follow_maze)."""

    name: str
    args: tuple[tuple[str, str], ...]
    setpoint: Value | None = None
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class UsePhrase:
    """A phrase defined in the mission, used as an action; the expand stage puts its body here."""

    name: str
    span: Span = NO_SPAN
    macro: str | None = None


Action = Move | Turn | Veer | Pan | Stop | Wait | Get | SetVar | MacroAction | UsePhrase
ACTIONS = (Move, Turn, Veer, Pan, Stop, Wait, Get, SetVar, MacroAction, UsePhrase)


def is_action(statement: object) -> TypeGuard[Action]:
    """A single motion, measurement, setting or use (not a block that holds statements)."""
    return isinstance(statement, ACTIONS)


# ---- statements


@dataclass(frozen=True, slots=True)
class Branch:
    condition: Condition | None  # None: the `otherwise` branch (check_fin)
    body: tuple[Statement, ...]
    span: Span = NO_SPAN


@dataclass(frozen=True, slots=True)
class If:
    branches: tuple[Branch, ...]
    prelude: tuple[Statement, ...] = ()  # measurements the conditions need (hoisted, §6.4.1)
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class Loop:
    """`while condition: body` (until is stored negated). The prelude runs before every test.
    With `within`, the loop also ends once that many seconds have passed since it began (a timer
    started before it, tested with the condition: "… for 30 seconds or until C")."""

    condition: Condition
    body: tuple[Statement, ...]
    prelude: tuple[Statement, ...] = ()
    span: Span = NO_SPAN
    macro: str | None = None
    within: float | None = None


@dataclass(frozen=True, slots=True)
class WaitWhile:
    """loop_wait: block while `condition` holds, the previous actions still running; with
    `within`, for at most that many seconds ("move forward for 5 seconds or until C")."""

    condition: Condition
    span: Span = NO_SPAN
    macro: str | None = None
    within: float | None = None


@dataclass(frozen=True, slots=True)
class Repeat:
    """`body` `count` times over ("twice", "3 times", "repeat 3 times, …"); lowered unrolled."""

    count: int
    body: tuple[Statement, ...]
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class Define:
    """`To NAME: body`: runs nothing where it stands; each use of NAME runs the body."""

    name: str
    body: tuple[Statement, ...]
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class Timed:
    """`for N seconds, body` / `follow the right wall for 5 seconds`: the body again and again
    until N seconds have passed since it began (tested between passes), then stop."""

    seconds: float
    body: tuple[Statement, ...]
    span: Span = NO_SPAN
    macro: str | None = None


@dataclass(frozen=True, slots=True)
class MacroUse:
    """What one use of a macro or a mission's phrase expanded to: its instructions take `span`
    (the sentence that used it) as their source and `macro` as their macro (the outermost use wins)."""

    body: tuple[Statement, ...]
    span: Span = NO_SPAN
    macro: str | None = None


Statement = Action | If | Loop | WaitWhile | Repeat | Define | Timed | MacroUse


def bodies(statement: Statement) -> tuple[tuple[Statement, ...], ...]:
    """The statement lists nested in a statement: an `if`'s branches, a block's body, a prelude."""
    branches = tuple(b.body for b in statement.branches) if isinstance(statement, If) else ()
    return branches + tuple(getattr(statement, name, ()) for name in ("body", "prelude"))


@dataclass(frozen=True, slots=True)
class Program:
    statements: tuple[Statement, ...]
    span: Span = NO_SPAN
    world: str | None = field(default=None)
    # the `# turning-radius:` line: turns as arcs of this radius (inches), the rover it was written for
    turning_radius: float | None = field(default=None)
    # where the text says `in place` / `on the spot`: a turn that must pivot, which no arc car makes
    pivots: tuple[Span, ...] = field(default=())

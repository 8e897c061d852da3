"""The items one sentence is built into (nlgraph/ir/build.py), besides the IR's own actions:
conditional heads, separators, `keep`, a bare direction, `wait` with no time."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TypeGuard

from nlgraph.diagnostics import Span
from nlgraph.ir import nodes as ir

# the end sensor a straight drive moves away from: its distance only grows while the rover drives on
RECEDING = {"forward": "back_distance", "backward": "forward_distance"}


def default_turn(action) -> TypeGuard[ir.Turn]:
    """`turn right` with neither angle nor time: read alone, the default 90°."""
    return isinstance(action, ir.Turn) and action.degrees is None and action.seconds is None and not action.continuous


def receded_from(motion) -> str | None:
    """The distance `motion` drives away from (a veer goes forward), or None for any other action."""
    if isinstance(motion, ir.Move):
        return RECEDING.get(motion.direction)
    return "back_distance" if isinstance(motion, ir.Veer) else None


def receding(condition: ir.Condition, away: str) -> ir.Condition:
    """`condition` as a wait that a drive away from `away` ends: each implied `at most` on that
    distance read as `at least` (driving away, it comes to the number by growing), and an unplaced
    `hit the wall` as the wall behind when the drive leaves the one ahead (it can hit only what is
    in its way)."""
    if isinstance(condition, (ir.AllOf, ir.AnyOf)):
        return dataclasses.replace(condition, terms=tuple(receding(t, away) for t in condition.terms))
    if isinstance(condition, ir.MacroCondition) and away == "forward_distance":
        return ir.hit_behind(condition)
    if isinstance(condition, ir.Compare) and condition.implied and condition.op == "less_equal" \
            and condition.left.name == away:
        return dataclasses.replace(condition, op="greater_equal")
    return condition


@dataclass(frozen=True, slots=True)
class Head:
    """A conditional head: `if C`, `otherwise if C`, `otherwise`, `while C`, `until C`, `when C`."""

    kind: str  # if | elif | else | while | until | when | repeat ("unless C" is read as "if not C")
    condition: ir.Condition | None
    span: Span
    count: int | None = None  # repeat: how many times
    seconds: float | None = None  # for / after: how long
    unless: bool = False  # an `if` written `unless C` (kept as `if not C`)
    whichever: bool = False  # `… for 5 seconds or until C`: the action's time or C, whichever comes first
    asked: bool = False  # `check whether C`: its branches may follow in the sentences after it

    @property
    def test(self) -> ir.Condition:
        """The condition of a head that has one (all but `otherwise`, `repeat`, `for`)."""
        assert self.condition is not None, f"a `{self.kind}` head has no condition"
        return self.condition


@dataclass(frozen=True, slots=True)
class Keep:
    """`keep A` / `continue A`: A again and again, until the condition that follows says stop."""

    action: ir.Action
    span: Span


@dataclass(frozen=True, slots=True)
class Bare:
    """A direction with no verb after a separator ("turn left, then right"): the verb before it."""

    direction: str
    bound: ir.Number | None
    span: Span


@dataclass(frozen=True, slots=True)
class Sep:
    """A separator (comma, `and`, `then`) between two items of a sentence."""

    span: Span
    then: bool = False  # says an order (`then`, `after that`, `next`, …), not only `and` or a comma


@dataclass(frozen=True, slots=True)
class WaitOn:
    """`wait` with no time: it waits on the condition that must follow (`wait until C`, `wait while C`)."""

    span: Span


Item = ir.Action | ir.Repeat | Head | Sep | Keep | WaitOn


def bounded(action) -> bool:
    """A motion that ends by itself (a distance, an angle or a time)."""
    if isinstance(action, ir.Move):
        return action.seconds is not None or action.inches is not None
    if isinstance(action, ir.Turn):
        return action.degrees is not None or action.seconds is not None
    if isinstance(action, ir.Veer):
        return action.seconds is not None
    return isinstance(action, ir.Wait)


def follows_its_action(items: list, k: int) -> bool:
    """Whether the head `items[k]` belongs to the action before it rather than to what comes after:
    right after the action (`turn left if C`), or set off by a comma and ending the sentence
    (`turn left, when C`) or followed by its `otherwise` (`turn left, if you can, otherwise …`)."""
    if k == 0 or isinstance(items[k - 1], Head):
        return False
    if not isinstance(items[k - 1], Sep):
        return True
    said = [item for item in items[:k] if not isinstance(item, Sep)]
    rest = [item for item in items[k + 1:] if not isinstance(item, Sep)]
    return bool(said) and not isinstance(said[-1], (Head, WaitOn)) and (
        not rest or items[k].kind == "if" and isinstance(rest[0], Head) and rest[0].kind in ("else", "elif"))

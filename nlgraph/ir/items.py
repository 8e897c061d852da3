"""The items one sentence is built into (nlgraph/ir/build.py), besides the IR's own actions:
conditional heads, separators, `keep`, a bare direction, `wait` with no time."""

from __future__ import annotations

from dataclasses import dataclass

from nlgraph.diagnostics import Span
from nlgraph.ir import nodes as ir

# the end sensor a straight drive moves away from: its distance only grows while the rover drives on
RECEDING = {"forward": "back_distance", "backward": "forward_distance"}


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

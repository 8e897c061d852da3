"""Sentences' items → nested statements: the conditional and continuation rules of thesis §4.2.1.

A conditional head opens a block whose body runs to the end of its sentence. The next sentence
continues the innermost open block when it is a continuation — it starts with `otherwise` (a new
branch of the innermost `if`) or `also` (more of the current body); any other sentence, or a new
paragraph, ends every open block (the thesis's "end" delimiter).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator
from dataclasses import dataclass, field

from nlgraph.diagnostics import Diagnostic, Span, fail, warn
from nlgraph.grammar.parse import REPEAT_WHAT_HELP
from nlgraph.ir import nodes as ir
from nlgraph.ir.build import uncountable
from nlgraph.ir.items import (Head, Item, Keep, Sep, WaitOn, bounded, default_turn, follows_its_action, receded_from,
                              receding)
from nlgraph.ir.explain import condition as condition_text
from nlgraph.ir.notes import implied_comparison

MOTIONS = (ir.Move, ir.Turn, ir.Veer)
MAX_NESTING = 64  # docs/limits.md: deeper nesting is refused before any stage recurses into it


@dataclass(frozen=True, slots=True)
class ParsedSentence:
    items: tuple[Item, ...]
    also: bool
    paragraph: int
    span: Span
    indent: int = 0
    opens_block: bool = False  # ends with a colon: the more indented sentences after it are its body
    if_so: bool = False  # starts with `if so`: more of the branch the test just before it opened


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


class _Assembler:
    def __init__(self):
        self.root: list = []
        self.stack: list[_Frame] = []
        self.errors: list[Diagnostic] = []
        # open colon blocks: (indentation of the head's line, depth of its frame in the stack)
        self.indented: list[tuple[int, int]] = []
        self.body_indents: list[int | None] = []  # per open colon block: its first body line's indentation
        self.too_deep = False
        self.waited_last = False  # the last condition opened was a `when` (a wait, which has no `otherwise`)
        self.new_paragraph = False  # the sentence is the first after a blank line, which ended every block
        self.reread: list[Diagnostic] = []  # W104s of waits read after the sentence before's drive

    def floor(self) -> int:
        """Frames at or below this depth belong to an indented block that is still open: only a
        line indented no deeper than the block's head ends it."""
        return self.indented[-1][1] if self.indented else 0

    def dedent(self, sentence: ParsedSentence) -> None:
        """A line indented no deeper than a block's head ends that block's body; at the head's own
        depth the block's choice stays open for an `otherwise`, at a shallower one it ends too. A
        line between the head's indentation and the body's is in neither for sure: an error."""
        indent = sentence.indent
        while self.indented and indent <= self.indented[-1][0]:
            head_indent, depth = self.indented.pop()
            self.body_indents.pop()
            self.close(depth if head_indent == indent else depth - 1)
        if not self.indented:
            return
        body_indent = self.body_indents[-1]
        if body_indent is None:
            self.body_indents[-1] = indent
        elif indent < body_indent:
            self.errors.append(fail(
                "E216", f"this line is indented less than the block's lines above it ({body_indent} columns) but "
                f"more than the line that opens the block ({self.indented[-1][0]}): is it in the block or after it?",
                sentence.span, f"indent it by {body_indent} to keep it in the block, or by {self.indented[-1][0]} "
                "to end the block"))

    def body(self) -> list:
        return self.stack[-1].body if self.stack else self.root

    def close(self, depth: int = 0) -> None:
        while len(self.stack) > depth:
            frame = self.stack.pop()
            statement = self._finish(frame)
            if statement is not None:
                self.body().append(statement)

    def _finish(self, frame: _Frame):
        (head, body), *others = frame.branches
        if head.asked and not body and [(h.kind, bool(b)) for h, b in others] == [("else", True)]:
            # "Check whether you see the ball. If not, turn left.": the answer no alone has a branch
            frame.branches = [(dataclasses.replace(head, condition=ir.negate(head.test)), others[0][1])]
        for head, body in frame.branches:
            # an action refused inside the branch has been reported already: not "no action" as well
            if not body and not any(error.span.start > head.span.start for error in self.errors):
                self.errors.append(fail(
                    "E203", f"missing information: `{_describe(head)}` has no action to run", head.span,
                    REPEAT_WHAT_HELP if head.kind == "repeat" else
                    "put the actions after a comma in the same sentence, e.g. `if …, turn the car left`, or "
                    "on lines indented under a line that ends with a colon" +
                    (", or in the next sentence after `If so,`" if head.kind in ("if", "elif") else "")))
        if any(not body for _, body in frame.branches):
            return None
        last = frame.branches[-1][1][-1]
        first = frame.branches[0][1][0]  # before the head in "turn left if C"
        start = first.span if first.span.start < frame.head.span.start else frame.head.span
        span = start.to(getattr(last, "span", frame.head.span))
        if frame.is_if:
            branches = [ir.Branch(h.condition, tuple(b), h.span) for h, b in frame.branches]
            alternative = branches[-1]
            if alternative.condition is None and len(alternative.body) == 1 and isinstance(alternative.body[0], ir.If):
                # "otherwise, if C, A": the same choice as "otherwise if C, A", so the same graph
                branches[-1:] = alternative.body[0].branches
            return ir.If(tuple(branches), span=span)
        if frame.head.kind == "repeat":
            body = frame.branches[0][1]
            if all(ir.goes_on(statement) for statement in body):  # "twice, move forward"
                self.errors.append(uncountable(span))
            return ir.Repeat(frame.head.count or 1, tuple(body), span=span)
        if frame.head.kind == "for":
            body = frame.branches[0][1]
            if len(body) == 1 and (default_turn(body[0]) or _half_turns(body)):  # "for 3 seconds, turn left": a turn
                # for 3 s, as "turn left for 3 seconds" is, not 90° (180°) turns again and again, the last past the time
                return dataclasses.replace(body[0], degrees=None, seconds=frame.head.seconds, span=span)
            return ir.Timed(frame.head.seconds or 0.0, tuple(body), span=span)
        condition = frame.head.test
        if frame.head.kind == "until":
            condition = ir.negate(condition)
        body = frame.branches[0][1]
        if _half_turns(body):
            self.errors.append(_half_turns_until(frame.head, span))
            return None
        if len(body) == 1 and default_turn(body[0]) and not _tests_the_walls(condition):
            # "until you see the ball, turn left" turns until then, as "turn left until …" does: 90° turns
            # tested between them would test facing four ways only. (A test of the walls about the car,
            # `until there is no wall ahead`, is made after each turn: turning on would spin through it.)
            body = [_continued(body[0])]
        return ir.Loop(condition, tuple(body), span=span)

    def innermost_if(self) -> int | None:
        for depth in range(len(self.stack) - 1, self.floor() - 1, -1):
            if self.stack[depth].is_if:
                return depth
        return None

    def alternative(self, head: Head) -> None:
        depth = self.innermost_if()
        if depth is None:
            said = f"`{_describe(head)}`"
            head_frame = self.stack[self.indented[-1][1] - 1] if self.indented else None
            if head_frame is not None and head_frame.is_if:
                self.errors.append(fail(
                    "E210", f"{said} is indented under the `if` of line {head_frame.head.span.line}, as a line of its "
                    "body, where it has no `if` of its own", head.span, f"put it at line {head_frame.head.span.line}'s "
                    f"indentation ({self.indented[-1][0]} columns), so that it is that choice's other branch"))
            elif self.new_paragraph and self.body() and isinstance(self.body()[-1], ir.If):
                self.errors.append(fail("E210", f"{said} after a blank line: the blank line ended the choice before it",
                                        head.span, "take out the blank line, so that it is the choice's other branch"))
            else:
                self.errors.append(fail("E210", f"{said} has no `if` before it", head.span,
                                        _WHEN_IS_A_WAIT if self.waited_last else "start the choice with `if …`, e.g. "
                                        "`if the car can turn left, turn the car left`"))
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
        if sentence.if_so and not (len(self.stack) > self.floor() and self.stack[-1].is_if and not self.stack[-1].has_else):
            # "Move forward. If so, turn left.": so what? (after "Check whether the car can turn left." it
            # is that test's branch; after an `otherwise`, which test would it be?)
            self.errors.append(fail("E229", "`if so` refers to the test the sentence before asks, and there is none "
                                    "open here", sentence.span, "say the test (`if the car can turn left, turn "
                                    "left`), or ask it just before: `Check whether the car can turn left. If so, "
                                    "turn left.`"))
            return
        items = [item.action if isinstance(item, Keep) and isinstance(item.action, WaitOn) else item  # "keep waiting
                 for item in _keep_unless(list(sentence.items))]  # until C" is a wait until C, no loop of waits
        self.errors.extend(_then_in_a_loop(items))
        first = items[0] if items else None
        continues = sentence.also or (isinstance(first, Head) and first.kind in ("else", "elif"))
        if not continues:
            self.close(self.floor())
        actions_here: list = []  # actions this sentence added at the current level
        trailing_if: int | None = None  # depth of an `A if C` block, closed by what follows
        previous: object = None
        last_item: object = None
        for k, item in enumerate(items):
            if isinstance(item, Sep):
                previous = item
                continue
            if trailing_if is not None:
                if not (isinstance(item, Head) and item.kind in ("else", "elif")):
                    self.close(trailing_if - 1)
                trailing_if = None  # an `otherwise` makes it an ordinary choice
            after_action = previous is not None and not isinstance(previous, (Sep, Head))
            before, previous = previous, item
            head_before, last_item = last_item, item  # the item before this one, separators aside
            if isinstance(item, Head) and item.kind in ("if", "when", "until", "while") and isinstance(before, Sep) \
                    and follows_its_action(items, k):
                after_action = True  # "turn left, when C" ends the sentence: C belongs to the action before it
            if isinstance(item, Keep):
                following = items[k + 1] if k + 1 < len(items) else None
                if not (isinstance(following, Head) and following.kind in ("until", "while")):
                    # "while C, keep following the wall": the loop does the keeping
                    in_loop = isinstance(head_before, Head) and head_before.kind in ("while", "until")
                    if not in_loop and (_steps(item.action) or not isinstance(item.action, MOTIONS)):
                        self.errors.append(fail(
                            "E203", "missing information: an action that goes on (`keep …`, `start turning …`) needs to know "
                            "when to stop", item.span,
                            "add a condition right after it, e.g. `keep turning right 5 degrees until the "
                            "camera sees the ball`"))
                        return  # (what follows in the sentence would attach to the sentence before)
                    # "keep moving forward [for 3 seconds]" is the motion itself (or the loop's body);
                    # "keep turning left" turns on, not 90°
                    item = _continued(item.action)
            if isinstance(item, WaitOn):
                following = items[k + 1] if k + 1 < len(items) else None
                if not (isinstance(following, Head) and following.kind in ("until", "while", "when")):
                    self.errors.append(fail("E203", "missing information: `wait` needs a time or a condition",
                                            item.span, "write e.g. `wait 2 seconds` or `wait until the camera sees "
                                            "the orange ball`"))
                    return
                continue  # the condition that follows makes the wait
            if isinstance(before, WaitOn) and isinstance(item, Head):  # "wait until C": a wait, and nothing else
                body = self.body()
                test = item.test if item.kind == "while" else \
                    ir.negate(self.after_the_drive(body[-1] if body else None, item.test))
                body.append(ir.WaitWhile(test, span=before.span.to(item.span)))
                continue
            if not isinstance(item, Head):
                self.body().append(item)
                actions_here.append(item)
                continue
            last = self.body()[-1] if after_action and self.body() else None
            if item.kind in ("else", "elif"):
                self.alternative(item)
                actions_here = []
            elif item.kind == "after":  # "after 2 seconds, stop": wait, then go on at this level
                waiting = ir.Wait(item.seconds or 0.0, span=item.span)
                if after_action and last is not None:  # "stop after 2 seconds": the wait comes first
                    self.body()[-1:] = [waiting, last]
                else:
                    self.body().append(waiting)
            elif item.kind == "if" and after_action and last is not None:
                # "turn left if C": C guards the action right before it (no comma between)
                self.body().pop()
                self.stack.append(_Frame(item, [(item, [last])]))
                self.waited_last = False
                trailing_if = len(self.stack)
                actions_here = []
            elif item.whichever:  # "move forward for 5 seconds or until C"
                ended = _whichever(last, item)
                if ended is None:
                    self.errors.append(fail(
                        "E224", f"`or {_describe(item)}` ends an action at whichever comes first, its time or the "
                        "condition, and here no action with a time of its own comes just before it",
                        item.span, "write it right after a drive, a turn, a follow or a wait with its time: `move "
                        "forward for 5 seconds or until the forward distance is less than 20 inches`"))
                    return
                self.body()[-1:] = ended
                actions_here[-1:] = ended
            elif item.kind in ("until", "while") and last is not None and _repeats(last):
                # "keep turning right 5 degrees until C", "turn right 5 degrees until C": again and again
                if _measured_drive(last):
                    self.errors.append(_measured_then_until(last, item))
                    return
                action = last.action if isinstance(last, Keep) else last
                if _half_turns([action]):
                    self.errors.append(_half_turns_until(item, last.span.to(item.span)))
                    return
                self.body().pop()
                condition = ir.negate(item.test) if item.kind == "until" else item.test
                self.body().append(ir.Loop(condition, (action,), span=last.span.to(item.span)))
            elif item.kind in ("until", "while") and after_action and isinstance(last, ir.Repeat):
                # "move forward 1 foot 3 times until C": 3 times, then a wait for C, is not what it says
                self.errors.append(fail(
                    "E224", f"a count, then `{_describe(item)}`: {last.count} times, or until the condition holds?",
                    last.span.to(item.span),
                    "say one end: the count alone (`move forward 1 foot 3 times`) or the condition (`keep moving "
                    "forward 1 foot until …`); to stop a counted repeat early, test the condition in it: `repeat 3 "
                    "times: if the camera does not see the ball, move forward 1 foot`"))
                return
            elif item.kind == "when" or (after_action and last is not None and item.kind in ("until", "while")):
                # "A until C" / "A when C" (no comma): a wait attached to A; what follows a
                # comma goes on at the same level. "A, while C, B" nests B in a loop instead.
                if isinstance(last, Keep):
                    self.body()[-1] = last = last.action
                    actions_here[-1] = last
                if isinstance(last, ir.Pan) and item.kind != "when":
                    # the head swings to its place at once: a sweep "until C" is not what it does
                    said = f"{item.kind} {condition_text(item.test)}"
                    self.errors.append(fail(
                        "E208", f"`{said}` after a pan: the pan head turns {last.direction} at once and stays "
                        "there: it does not sweep while this waits", last.span.to(item.span),
                        f"to wait with the camera there, say so: `pan the camera {last.direction}. wait {said}`; "
                        f"to look about, turn the car: `turn right 5 degrees at a time {said}`"))
                    return
                if item.kind != "when":
                    # "turn left until C" turns until C; "turn left when C" waits, then turns 90°
                    self.body()[-1] = last = _continued(last)
                    actions_here[-1] = last
                self.wait(item, actions_here, trailing=after_action)
            else:
                if len(self.stack) >= MAX_NESTING:
                    if not self.too_deep:
                        self.errors.append(fail("E215", f"conditions and loops are nested more than {MAX_NESTING} deep",
                                                item.span, "end some blocks (a new sentence without `also` ends "
                                                "them), or split the mission"))
                    self.too_deep = True
                    return
                self.stack.append(_Frame(item, [(item, [])]))
                self.waited_last = False
                actions_here = []
        if sentence.opens_block:
            self.open_block(sentence, items)

    def open_block(self, sentence: ParsedSentence, items: list) -> None:
        """`while C:` / `otherwise:` at the end of a line: the lines indented under it are the body."""
        last = next((item for item in reversed(items) if not isinstance(item, Sep)), None)
        if isinstance(last, Head) and self.stack and not self.stack[-1].body:
            self.indented.append((sentence.indent, len(self.stack)))
            self.body_indents.append(None)
            return
        if isinstance(last, Head) and any(error.span == last.span for error in self.errors):
            return  # an `otherwise` refused already: its colon opens nothing because of that
        self.errors.append(fail("E214", "a colon at the end of a line opens a block only after a condition, "
                                "`otherwise` or `repeat N times`", sentence.span,
                                "end the line with a full stop, or start it with `if`, `while`, `until` or "
                                "`repeat N times`"))

    def wait(self, head: Head, actions_here: list, trailing: bool) -> None:
        """`when C, A` waits for C, then does A; `A until C` does A, waits for C, then stops."""
        self.waited_last = head.kind == "when"
        body = self.body()
        under = len(body) - (2 if trailing and head.kind == "when" else 1)  # the motion under way ("stop when C":
        # the stop is already in the body)
        # "Turn right. When you see the ball, stop.": turn until then — a reading the turn sweeps past,
        # not a test of the walls about the car, which turning on would spin through ("turn left. when
        # the car can turn right, do so" turns left, then waits)
        if under >= 0 and default_turn(body[under]) and not _tests_the_walls(head.test):
            body[under] = _continued(body[under])
        if head.kind == "when" and under >= 0 and _follow(body[under]):
            # "Follow the right wall. Stop when you see the ball.": follow until then, as `… and stop when`
            # reads — alone the follow ends at the first wall ahead, and the wait would hold the rover there
            body[under] = ir.Loop(ir.negate(head.test), (body[under],), span=body[under].span.to(head.span))
            return
        test = self.after_the_drive(body[under] if under >= 0 else None, head.test)
        waiting = ir.WaitWhile(ir.negate(test) if head.kind in ("when", "until") else test, span=head.span)
        if head.kind == "when" and trailing:
            moved = body.pop()  # "stop when C": the action comes after the wait
            body.extend([waiting, moved])
            return
        body.append(waiting)
        if trailing and any(isinstance(a, MOTIONS) for a in actions_here):
            body.append(ir.Stop(span=head.span))

    def after_the_drive(self, drive, test: ir.Condition) -> ir.Condition:
        """A wait in a new sentence right after a drive with no end, read as the same sentence would
        read it (build's `_implied_by_motion`): "Move backward. When you are 30 inches from the wall,
        stop." waits for the forward distance to grow to 30 in, and `Stop when you hit the wall` for
        the wall behind. Each comparison turned so gets its W104 again, in place of the sentence's."""
        away = receded_from(drive) if drive is not None and ir.goes_on(drive) else None
        if away is None:
            return test
        turned = receding(test, away)
        unchanged = {id(c) for c in ir.leaves(test)}
        self.reread.extend(implied_comparison(c) for c in ir.leaves(turned)
                           if isinstance(c, ir.Compare) and c.implied and id(c) not in unchanged)
        return turned


def _then_in_a_loop(items: list) -> list[Diagnostic]:
    """W109 for "while C, A, then B" with B a motion that ends by itself or a wait: a loop's body
    runs to the end of its sentence (thesis §4.2.1), so B is done on every pass, where the `then`
    may have meant once, after the loop ("until the camera sees the ball, turn right 5 degrees,
    then move forward 1 foot")."""
    said = [item for item in items if not isinstance(item, Sep) or item.then]
    if not (said and isinstance(said[0], Head) and said[0].kind in ("while", "until")):
        return []
    for before, then, after in zip(said, said[1:], said[2:], strict=False):
        if isinstance(then, Sep) and not isinstance(before, (Sep, Head)) and bounded(after):
            return [warn("W109", f"`{_describe(said[0])}` repeats everything up to the sentence's end, so what follows "
                         "this `then` is done on every pass, not once after the loop", then.span,
                         "to do it once the loop has ended, start a new sentence before it (`…. Then …`); to keep "
                         "it in the loop, write `and` or a comma")]
    return []


def _keep_unless(items: list) -> list:
    """`keep A unless C` and `unless C, keep A` say how long to keep A: until C (read as a single
    `if not C`, the rover would start A and the mission end at once)."""
    words = [(k, item) for k, item in enumerate(items) if not isinstance(item, Sep)]
    out = list(items)
    for n, (k, item) in enumerate(words):
        near = words[max(0, n - 1):n + 2]  # the items right before and after it
        if isinstance(item, Head) and item.unless and any(isinstance(i, Keep) for _, i in near):
            out[k] = Head("until", ir.negate(item.test), item.span)
    return out


def _steps(action) -> bool:
    """A motion that ends after a step, which `keep` would repeat without saying how often: a turn
    by an angle ("keep turning right 5 degrees" needs an `until`)."""
    return isinstance(action, ir.Turn) and action.degrees is not None or isinstance(action, ir.Wait)


def _tests_the_walls(condition: ir.Condition) -> bool:
    """Whether a condition tests the walls about the car (`can turn left`, `there is a wall ahead`):
    a macro's scan, which a turn going on meanwhile would spin through."""
    return any(isinstance(c, ir.MacroCondition) for c in ir.leaves(condition))


def _half_turns(body) -> bool:
    """A loop's body of one `turn around`: 180° a pass, the condition tested facing two ways only."""
    return len(body) == 1 and isinstance(body[0], ir.Turn) and body[0].direction == "around" and body[0].seconds is None


def _half_turns_until(head: Head, span: Span) -> Diagnostic:
    """"turn around until you see the ball": half turns, the test made facing each way only, or a
    spin that goes on until then? nlgraph does not guess."""
    said = _describe(head)
    return fail("E208", f"`turn around` and `{said}`: half turns, with the condition tested only facing one way and "
                "then the other, or a turn that goes on until then?", span,
                f"for a turn that goes on, say a side: `turn left {said}`; for steps, their angle: `turn left 30 "
                f"degrees at a time {said}` (with the same condition)")


def _follow(action) -> bool:
    """A wall or maze follow with no end of its own (no time, no loop about it)."""
    return isinstance(action, ir.MacroAction) and action.name in ("follow_wall", "follow_maze")


def _continued(action):
    """The motion `keep` asks for on its own: a turn with neither angle nor time turns on."""
    if isinstance(action, ir.Turn) and action.degrees is None and action.seconds is None:
        return dataclasses.replace(action, continuous=True)
    return action


def _whichever(last, head: Head) -> list | None:
    """`A for N seconds or until C`: A going on, for at most N seconds while C does not hold (a
    wait on the timer and C together), then a stop when A moves the rover; None when `last` has
    no time of its own to bound."""
    action = last.action if isinstance(last, Keep) else last
    waiting = ir.negate(head.test) if head.kind == "until" else head.test
    if isinstance(action, ir.Wait):
        return [ir.WaitWhile(waiting, span=action.span.to(head.span), within=action.seconds)]
    if isinstance(action, ir.Stop) and action.seconds is not None:  # stay stopped that long, or until C
        return [dataclasses.replace(action, seconds=None), ir.WaitWhile(waiting, span=head.span, within=action.seconds)]
    if isinstance(action, MOTIONS) and action.seconds is not None:
        going = dataclasses.replace(action, seconds=None)
        if isinstance(going, ir.Turn):
            going = dataclasses.replace(going, continuous=True)
        return [going, ir.WaitWhile(waiting, span=head.span, within=action.seconds), ir.Stop(span=head.span)]
    if isinstance(action, ir.Timed):  # "follow the maze for 30 seconds or until C": its steps, in one loop
        return [ir.Loop(waiting, action.body, span=action.span.to(head.span), within=action.seconds),
                ir.Stop(span=head.span)]
    return None


def _measured_drive(item) -> bool:
    """A drive given its own length or time, or a turn its own time, not asked to go on ("move
    forward 2 feet" before an `until`: 2 feet, or until? `keep moving forward 6 inches until C`
    says steps). A turn by an angle before `until` is table 6.4's step ("turn right 5 degrees
    until you see the ball")."""
    return isinstance(item, ir.Move) and (item.inches is not None or item.seconds is not None) or \
        isinstance(item, (ir.Veer, ir.Turn)) and item.seconds is not None


def _measured_then_until(motion, head: Head) -> Diagnostic:
    """E224 for a drive's length or time (a turn's time) before `until`/`while`: which end?"""
    turn = isinstance(motion, ir.Turn)
    timed = motion.seconds is not None
    amount = "time" if timed else "length"
    helps = [f"to stop when the condition holds, drop the {amount} (`{_verb(motion)} until …`)",
             "to go in steps, say so: " + ("`keep turning left 10 degrees until …`" if turn else
                                            "`keep moving forward 6 inches until …`")]
    if timed:
        helps.append(f"to stop at whichever comes first, say `or`: `{_verb(motion)} for {motion.seconds:g} seconds or "
                     f"{head.kind} …`")
    return fail("E224", f"a {'turn' if turn else 'drive'} with a {amount} of its own, then `{_describe(head)}`: "
                f"{'that long' if timed else 'that far'}, or until the condition holds? (repeated until it holds, it "
                "would go on past its own end)", motion.span.to(head.span), "; ".join(helps))


def _verb(motion) -> str:
    if isinstance(motion, ir.Turn):
        return f"turn {motion.direction}"
    return f"veer {motion.direction}" if isinstance(motion, ir.Veer) else f"move {motion.direction}"


def _repeats(item) -> bool:
    """Whether `item until C` means doing the item again and again: a motion that ends by itself,
    a macro's step ("follow the right wall until C" is one step of wall following again and
    again until C, as "until C, follow the right wall" is — not the whole standalone follow, then a
    wait for C), or a phrase the mission defines ("wiggle until C": its steps again and again, as
    `until C, wiggle` — not one wiggle, then a wait with nothing moving)."""
    action = item.action if isinstance(item, Keep) else item
    return bounded(action) or isinstance(action, (ir.MacroAction, ir.UsePhrase))


# "When the car can turn left, turn left. Otherwise, …": `when` waits for its condition, however
# long, so nothing is left for an `otherwise`; the writer meant a choice made now
_WHEN_IS_A_WAIT = ("`when C, …` waits until C holds, so it has no `otherwise`; to choose now, write `if`: `if the car "
                   "can turn left, turn the car left. otherwise, …`")


def _describe(head: Head) -> str:
    return {"if": "if …", "elif": "otherwise if …", "else": "otherwise", "while": "while …",
            "until": "until …", "when": "when …", "repeat": "repeat …", "for": "for …",
            "after": "after …"}[head.kind]


def blocks(sentences: list[ParsedSentence]) -> tuple[list[ir.Statement], list[Diagnostic]]:
    """Nest the sentences' items into statements; report misplaced `otherwise` and empty bodies."""
    assembler = _Assembler()
    paragraph = None
    previous: ParsedSentence | None = None
    for sentence in sentences:
        if previous is not None and _indented_under_no_block(sentence, previous):
            assembler.errors.append(fail(
                "E216", f"this line is indented under line {previous.span.line}, which starts with a condition but "
                "opens no block: is it part of that condition's actions, or after them?", sentence.span,
                f"to make it part of them, end line {previous.span.line}'s condition with a colon and put every "
                f"action on the lines indented under it; to run it after them, indent it as line {previous.span.line}"))
        previous = sentence
        assembler.dedent(sentence)
        assembler.new_paragraph = paragraph is not None and sentence.paragraph != paragraph
        if assembler.new_paragraph:
            assembler.close(assembler.floor())
        paragraph = sentence.paragraph
        assembler.sentence(sentence)
    assembler.close()
    return assembler.root, assembler.errors + assembler.reread + list(_walls_unsaid(assembler.root))


def _indented_under_no_block(sentence: ParsedSentence, previous: ParsedSentence) -> bool:
    """A line indented deeper than the sentence before it, which starts with a condition (`While
    C, A.` or `If C, A.`) but ends with a full stop, not a colon: "While you cannot see the ball,
    move forward 1 foot.\n    Turn right 5 degrees." looks like a loop of both and ran the turn once,
    after it. An `otherwise` or `also` there joins that condition whatever its indentation."""
    said = [item for item in previous.items if not isinstance(item, Sep)]
    opening = next((item for item in sentence.items if not isinstance(item, Sep)), None)
    # (a condition with no action at all is E203 already: `when C` alone on its line)
    return bool(said) and isinstance(said[0], Head) and sentence.indent > previous.indent and not previous.opens_block \
        and not all(isinstance(item, Head) for item in said) \
        and sentence.paragraph == previous.paragraph and sentence.span.line > previous.span.end_line \
        and not sentence.also and not sentence.if_so \
        and not (isinstance(opening, Head) and opening.kind in ("else", "elif"))


def _walls_unsaid(statements) -> Iterator[Diagnostic]:
    """E208 for a loop that follows a side wall until `there is no wall` (or `an opening`) without
    saying where: read as the way ahead, as everywhere else, it would not be the wall followed."""
    for statement in statements:
        if isinstance(statement, ir.Loop):
            sides = [dict(a.args).get("side") for a in statement.body
                     if isinstance(a, ir.MacroAction) and a.name == "follow_wall"]
            unsaid = [c for c in ir.leaves(statement.condition)
                      if isinstance(c, ir.MacroCondition) and c.name == "exists" and c.implied]
            if sides and unsaid:
                yield fail("E208", f"which wall? a wall or an opening with no side named is the one ahead, and the "
                           f"rover follows the {sides[0]} wall", unsaid[0].span,
                           f"say where: `there is no wall on the {sides[0]}` (`an opening on the {sides[0]}`), or "
                           "`… ahead`")
        for body in ir.bodies(statement):
            yield from _walls_unsaid(body)

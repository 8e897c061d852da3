"""Parse tree → typed IR items of one sentence: actions and conditional heads, in order."""

from __future__ import annotations

import dataclasses
import re

from lark import Token, Transformer

from nlgraph.diagnostics import CompileError, Diagnostic, Source, Span, fail
from nlgraph.grammar.terms import KeyTerm
from nlgraph.grammar.parse import TermToken, parse, take_paces
from nlgraph.ir import nodes as ir
from nlgraph.ir.explain import macro_phrase
from nlgraph.ir.items import Bare, Head, Item, Keep, Sep, WaitOn, default_turn, receded_from, receding
from nlgraph.ir.notes import notes
from nlgraph.vocabulary import DISTANCES, MEASURABLE, SETTABLE, VARIABLES


class Word(str):
    """A direction, side or unit word that remembers where it was written."""

    span: Span
    scale: float = 1.0
    asked: bool = False  # an `if` said `check whether` (nlgraph/ir/blocks.py)


MAX_MAGNITUDE = 1e6  # far beyond any distance, time or angle the rover can use


def _magnitude(number, unit) -> float:
    """The number in internal units (inches, seconds, degrees), refused when not a sane magnitude."""
    value = float(number.value) * (unit.scale if unit is not None else 1.0)
    if not abs(value) <= MAX_MAGNITUDE:  # also catches inf and nan
        term = number.term
        raise CompileError([fail("E302", f"`{term.text}` is too large: numbers must be at most "
                                 f"{MAX_MAGNITUDE:g} in inches, seconds or degrees", term.span,
                                 "use a number the rover can act on, e.g. `for 2 seconds`")])
    return value


def _edge(child, last: bool) -> Span | None:
    if child is None:
        return None
    if isinstance(child, TermToken):
        return child.term.span
    span = getattr(child, "span", None)
    if isinstance(span, Span):
        return span
    if isinstance(child, (list, tuple)):
        for item in (reversed(child) if last else child):
            found = item if isinstance(item, Span) else _edge(item, last)
            if found is not None:
                return found
    return None


def _word(value: str, children) -> Word:
    word = Word(value)
    word.span = _Builder._span(children)
    return word


class _Builder(Transformer):
    """Stateless callbacks that the LALR parser runs as it reduces (no parse tree is made)."""

    @staticmethod
    def _span(children) -> Span:
        first, last = _edge(children, False), _edge(children, True)
        assert first is not None and last is not None, "every rule covers at least one key term"
        return first.to(last)

    @staticmethod
    def _term(token) -> KeyTerm:
        return token.term

    # ---- sentence structure
    def start(self, children):
        also, sep, items = children  # [ALSO] [sep] seq, or [ALSO] [sep] bare_run
        if sep is not None and isinstance(items[0], Bare):
            items = [sep, *items]  # "Then right.": the separator says a verb said before it goes on
        return items, also is not None

    def seq_action(self, children):
        return [item for child in children if child is not None for item in (child if isinstance(child, list) else [child])]

    head_part = bare_run = seq_action

    def sep(self, children):
        return Sep(self._span(children), any(isinstance(c, Token) and c.type == "AND" and self._term(c).text.lower()
                                             != "and" for c in children))

    def cond_head(self, children):
        kw, condition = children
        if kw == "unless":
            return Head("if", ir.negate(condition), self._span(children), unless=True)
        return Head(kw, condition, self._span(children), asked=kw.asked)

    def whichever_head(self, children):
        _or, kw, condition = children
        return Head(kw.type.lower(), condition, self._span(children), whichever=True)

    def else_head(self, children):
        return Head("else", None, self._span(children))

    def elif_head(self, children):
        return Head("elif", children[2], self._span(children))

    def elif_unless_head(self, children):
        return Head("elif", ir.negate(children[2]), self._span(children))

    def repeat_head(self, children):
        return Head("repeat", None, self._span(children), _count(children[1]))

    def timed_part(self, children):
        _for, number, unit, sep, rest = children
        head_span = self._span([_for, number, unit])
        seconds = self._seconds(ir.Number(_magnitude(number, unit), str(unit), head_span), "`for …`")
        head = Head("for", None, head_span, seconds=_positive(seconds, number))
        return self.seq_action([head, sep, rest])

    def after_head(self, children):
        _after, number, unit = children
        seconds = self._seconds(ir.Number(_magnitude(number, unit), str(unit), self._span(children)), "`after …`")
        return Head("after", None, self._span(children), seconds=_positive(seconds, number))

    # ---- repetition
    def keep(self, children):
        return Keep(children[-1], self._span(children))  # "[the car should] keep …"

    def keep_going(self, children):
        _car, _keep, direction, bound = children
        span = self._span(children)
        return Keep(self._move(direction, bound, span), span)  # the verb unsaid: "continue forward"

    def repeated(self, children):
        action, count = children[-2], children[-1]
        if isinstance(action, WaitOn):  # "wait twice until C": what would come twice?
            raise CompileError([fail("E203", "missing information: a `wait` with no time cannot be counted",
                                     self._span(children),
                                     "give the wait a time (`wait 2 seconds twice`), or repeat a whole action: "
                                     "`repeat 2 times, move forward 1 foot`")])
        if ir.goes_on(action):
            raise CompileError([uncountable(self._span(children))])
        return ir.Repeat(_count(count), (action,), self._span(children))

    def bare_action(self, children):
        direction, bound = children
        return Bare(direction, bound, self._span(children))

    def bare_dir(self, children):
        return _word(children[0].type.lower(), children)

    def cond_kw(self, children):
        word = _word(children[0].type.lower(), children)
        word.asked = children[0].value == "check whether"
        return word

    # ---- values
    def unit(self, children):
        """A unit word: its internal unit, remembering the scale to it ("ft" = 12 in)."""
        unit, _, scale = children[0].value.partition("*")
        word = _word(unit, children)
        word.scale = float(scale) if scale else 1.0
        return word

    def value(self, children):
        if children[0].type == "VAR":
            return ir.Var(children[0].value, self._span(children))
        unit = children[1] if len(children) > 1 else None
        return ir.Number(_magnitude(children[0], unit), unit and str(unit), self._span(children))

    def bound(self, children):
        _for, number, unit = children
        value = _magnitude(number, unit)
        if value <= 0:
            raise CompileError([fail("E301", f"`{self._term(number).text}` must be greater than zero",
                                     self._term(number).span, "use a positive amount, e.g. `for 2 seconds`")])
        return ir.Number(value, str(unit), self._span(children))

    def relation(self, children):
        kind = children[0].type
        return _word({"GREATER": "greater", "LESS": "less", "EQUAL": "equal", "ATLEAST": "greater_equal",
                      "ATMOST": "less_equal"}[kind], children)

    def relation_value(self, children):
        negation, relation, value, or_more = children
        if or_more is not None and relation is not None:  # (after a word dropped between: "distance under is 10 or more")
            raise CompileError([fail("E202", f"`{self._term(or_more).text}` after a comparison word: two comparisons for "
                                     "one amount", self._span(children), "keep one: `less than 10 inches` or "
                                     "`10 inches or more`")])
        if or_more is not None:
            relation = _word(or_more.value, [or_more])
        return negation is not None, relation, value, self._span(children)

    def _compare(self, var: ir.Var, relation_value, span: Span) -> ir.Compare:
        negated, relation, value, _ = relation_value
        implied = relation is None
        if implied:
            relation = "less_equal" if var.name in DISTANCES else "equal"
        op = ir.NEGATED[relation] if negated else relation
        return ir.Compare(var, op, value, span, implied)

    # ---- conditions
    def compare(self, children):
        var_token, _is, relation_value = children
        return self._compare(ir.Var(var_token.value, self._term(var_token).span), relation_value, self._span(children))

    def _shared(self, children):
        """"the left distance or the right distance is less than 10 inches": one test per quantity."""
        relation_value = children[-1]
        span = self._span(children)
        return tuple(self._compare(ir.Var(t.value, self._term(t).span), relation_value, span)
                     for t in children if isinstance(t, Token) and t.type == "VAR")

    def compare_any(self, children):
        return ir.AnyOf(self._shared(children), self._span(children))

    def compare_all(self, children):
        return ir.AllOf(self._shared(children), self._span(children))

    def any_of(self, children):
        left, _or, right = children
        terms = (left.terms if isinstance(left, ir.AnyOf) else (left,)) + (right,)
        return ir.AnyOf(terms, self._span(children))

    def all_of(self, children):
        left, _and, right = children
        terms = (left.terms if isinstance(left, ir.AllOf) else (left,)) + (right,)
        return ir.AllOf(terms, self._span(children))

    def _gapped(self, left, relation_value, kind: str) -> ir.Compare:
        """"the left distance is less than 30 or more than 50 inches": the comparison after `or`
        (`and`) is of the quantity compared just before it."""
        terms = left.terms if isinstance(left, (ir.AnyOf, ir.AllOf)) else (left,)
        before, span = terms[-1], relation_value[3]
        hint = f"name it, e.g. `… {kind} the left distance is more than 50 inches`"
        if not isinstance(before, ir.Compare):
            raise CompileError([fail("E203", f"missing information: the comparison after `{kind}` has no quantity, "
                                     "and the condition before it compares none", span, hint)])
        if len(terms) > 1 and terms[-2].span == before.span:  # "the left distance or the right distance is …"
            raise CompileError([fail("E203", f"missing information: the comparison after `{kind}` has no quantity, "
                                     "and the one before it compares two: of which?", span, hint)])
        return self._compare(before.left, relation_value, span)

    def any_of_gapped(self, children):
        left, _or, relation_value = children
        return self.any_of([left, _or, self._gapped(left, relation_value, "or")])

    def all_of_gapped(self, children):
        left, _and, relation_value = children
        return self.all_of([left, _and, self._gapped(left, relation_value, "and")])

    def distance_from(self, children):
        _car, _is, relation_value, _from, wall = children
        return self._compare(ir.Var(_DISTANCE_TO[wall], self._span(children)), relation_value, self._span(children))

    def distance_from_you(self, children):
        """"until you are 10 inches from the wall": `you` is the rover."""
        _is, relation_value, _from, wall = children
        return self._compare(ir.Var(_DISTANCE_TO[wall], self._span(children)), relation_value, self._span(children))

    def wall_ahead(self, children):
        return "forward"  # "from the wall": the one the rover drives at (thesis table 6.3)

    def wall_at(self, children):
        """"the left wall", "the wall behind it": the direction the wall is in."""
        return next(c for c in children if isinstance(c, str) and not isinstance(c, Token))

    def obstacle_distance(self, children):
        """"the wall is closer than 20 inches": how far the wall ahead is."""
        _obstacle, _is, relation_value = children
        span = self._span(children)
        return self._compare(ir.Var("forward_distance", span), relation_value, span)

    def side_obstacle_distance(self, children):
        """"the wall in front is more than 30 inches away", "the wall on the left is under 20 inches"."""
        _obstacle, direction, _is, relation_value = children
        span = self._span(children)
        return self._compare(ir.Var(_DISTANCE_TO[direction], span), relation_value, span)

    def side_obstacle_distance_first(self, children):
        """"the left wall is closer than 10 inches", "the front wall is more than 30 inches away"."""
        direction, obstacle, *rest = children
        return self.side_obstacle_distance([obstacle, direction, *rest])

    def ability(self, children):
        _car, _can, negation, _turn, direction = children
        return ir.MacroCondition("can_turn", (("direction", direction),), negation is not None, self._span(children))

    def sight(self, children):
        negated = any(isinstance(c, Token) and c.type == "NOT" for c in children)
        return ir.BallSeen(not negated, self._span(children))

    def collision(self, children):
        """"about to hit the wall": the one ahead unless said (a backward drive makes it the one
        behind, `_implied_by_motion`), "the wall behind": that one."""
        _car, _can, negation, _hit, _obstacle, direction = children
        if direction in ("left", "right"):
            raise CompileError([fail("E202", f"the rover drives only forward and backward, so it can hit only the "
                                     f"wall ahead or behind, not the {direction} wall", self._span(children),
                                     f"to stop near the {direction} wall, write `until the {direction} distance is "
                                     "less than 10 inches`")])
        return ir.MacroCondition("hit", (("direction", direction or "forward"),), negation is not None,
                                 self._span(children), implied=direction is None)

    def collision_first(self, children):
        car, can, negation, hit, direction, obstacle = children
        return self.collision([car, can, negation, hit, obstacle, direction])

    def existence(self, children):
        negated = any(isinstance(c, Token) and c.type == "NOT" for c in children)
        said = next((c for c in children if isinstance(c, str) and not isinstance(c, Token)), None)
        return ir.MacroCondition("exists", (("direction", said or "forward"),), negated, self._span(children),
                                 implied=said is None)

    def direction(self, children):
        # by token type: a phrase standing for several tokens ("back up") has one value for all
        return _word(children[0].type.lower(), children)

    turn_dir = move_dir = side = direction

    def pan_dir(self, children):
        kind = children[0].type.lower()
        return _word("center" if kind == "forward" else kind, children)

    # ---- actions
    def move_distance_first(self, children):
        _car, _move, _car2, bound, direction = children
        return self._move(direction, bound, self._span(children))

    def move(self, children):
        _car, _move, _car2, direction, bound = children
        return self._move(direction, bound, self._span(children))

    def _move(self, direction, bound, span):
        if bound is None:
            return ir.Move(direction or "forward", span=span)
        if bound.unit == "s":
            return ir.Move(direction or "forward", seconds=bound.value, span=span)
        if bound.unit == "in":
            return ir.Move(direction or "forward", inches=bound.value, span=span)
        raise CompileError([fail("E204", "a movement is measured in seconds or inches", bound.span,
                                 "write e.g. `move forward for 2 seconds` or `move forward 24 inches`")])

    def _turn(self, direction, bound, span):
        if bound is None:
            return ir.Turn(direction, degrees=180.0 if direction == "around" else None, span=span)
        if bound.unit == "deg" and direction == "around" and bound.value != 180.0:
            # "turn 45 degrees around": a half turn, or 45 degrees to a side nobody named?
            raise CompileError([fail("E208", f"`around` with {bound.value:g}°: `turn around` is a half turn, and "
                                     f"{bound.value:g}° has no side", span,
                                     f"say which way: `turn left {bound.value:g} degrees` or `turn right "
                                     f"{bound.value:g} degrees`; or `turn around` for a half turn")])
        if bound.unit == "deg":
            return ir.Turn(direction, degrees=bound.value, span=span)
        if bound.unit == "s":
            return ir.Turn(direction, seconds=bound.value, span=span)
        raise CompileError([fail("E204", "a turn is measured in degrees or seconds", bound.span,
                                 "write e.g. `turn the car right 5 degrees` or `turn left for 2 seconds`")])

    def turn(self, children):
        _car, _turn, _car2, _to, direction, bound = children
        return self._turn(direction, bound, self._span(children))

    def turn_angle_first(self, children):
        _car, _turn, _car2, bound, _to, direction = children
        return self._turn(direction, bound, self._span(children))

    def pan(self, children):
        return ir.Pan(children[-1], span=self._span(children))

    def pan_with_camera(self, children):
        return ir.Pan(children[-3], span=self._span(children))

    def center_camera(self, children):
        return ir.Pan("center", span=self._span(children))

    def stop(self, children):
        bound = children[-1]
        return ir.Stop(span=self._span(children), seconds=self._seconds(bound, "a stop") if bound else None)

    @staticmethod
    def _seconds(bound: ir.Number, what: str) -> float:
        if bound.unit != "s":
            raise CompileError([fail("E204", f"{what} lasts a number of seconds", bound.span,
                                     "write e.g. `for 5 seconds`")])
        return bound.value

    def _timed(self, action, bound, span):
        if bound is None:
            return action
        return ir.Timed(self._seconds(bound, "a repeated action"), (action,), span=span)

    def get(self, children):
        token = children[-1]
        term = self._term(token)
        if token.value not in MEASURABLE:
            raise CompileError([fail("E205", f"`{term.text}` is not a sensor reading, so it cannot be measured",
                                     term.span, f"set it instead: `set the {term.text} to the left distance`")])
        return ir.Get(ir.Var(token.value, term.span), span=self._span(children))

    def get_as(self, children):
        """"record the left distance as the measurement value": measure it, then store it."""
        *_, get_word, var, _as, token = children
        get = self.get([get_word, var])
        return [get, self.set([None, None, token, None, None, get.var])]

    def set_equal(self, children):
        """"set the measurement value equal to the left distance"."""
        *_, set_word, token, car, _equal, to, value = children  # [the car should] set …
        return self.set([None, set_word, token, car, to, value])

    def set_as(self, children):
        """"store the left distance as the measurement value", "save 30 inches in the measurement value"."""
        *_, set_word, value, _as, token = children
        return self.set([None, set_word, token, None, None, value])

    def set(self, children):
        _subject, _set, token, _car, _to, value = children
        term = self._term(token)
        if token.value not in SETTABLE:
            raise CompileError([fail("E205", f"`{term.text}` is measured by the rover and cannot be set",
                                     term.span, f"measure it with `get the {token.value.replace('_', ' ')}`, or set the measurement value")])
        if token.value == "speed" and isinstance(value, ir.Number):
            if not 0 <= value.value <= 100 or value.unit not in (None, "percent"):
                raise CompileError([fail("E302", f"speed must be between 0 and 100 (percent of top speed), not {_fmt(value)}",
                                         value.span, "write e.g. `set the speed of the car to 50`")])
            if 0 < value.value < 1:  # "set the speed to half": a fraction, not a percent under 1
                raise CompileError([fail("E302", f"a speed of {_fmt(value)} is under 1 percent of top speed",
                                         value.span, f"speed is a percent of top speed: for "
                                         f"{value.value * 100:g} percent write `{value.value * 100:g} percent`")])
        if token.value == "measurement_value" and isinstance(value, ir.Number):
            if value.value < 0 or value.unit not in (None, "in"):
                raise CompileError([fail("E302", f"the measurement value is a distance in inches, not {_fmt(value)}",
                                         value.span, "write e.g. `set the measurement value to 20 inches`")])
        if isinstance(value, ir.Var) and value.name in VARIABLES \
                and VARIABLES[value.name].unit != VARIABLES[token.value].unit:  # "set the speed to the left distance"
            said = {"in": "a distance in inches", "percent": "a percent of top speed", None: "true or false"}
            example = "to 50" if token.value == "speed" else "to the left distance"
            raise CompileError([fail("E302", f"the {term.text} is {said[VARIABLES[token.value].unit]} and the "
                                     f"{value.name.replace('_', ' ')} {said[VARIABLES[value.name].unit]}, so one "
                                     "cannot be set to the other", value.span,
                                     f"write e.g. `set the {term.text} {example}`")])
        return ir.SetVar(ir.Var(token.value, term.span), value, span=self._span(children))

    def phrase(self, children):
        return ir.UsePhrase(children[-1].value, span=self._span(children))

    def avoid(self, children):
        return ir.MacroAction("avoid", (), span=self._span(children))

    def follow(self, children):
        _car, _follow, side_before, _obstacle, side_after, _using, setpoint, bound = children
        span = self._span(children)
        if side_before and side_after and side_before != side_after:
            raise CompileError([fail("E202", "the wall to follow is given twice, with different sides", span,
                                     "say `follow the left wall` or `follow the right wall`")])
        side = side_before or side_after
        if side is None:
            raise CompileError([fail("E203", "missing information: which wall should the car follow?", span,
                                     "say `follow the left wall` or `follow the right wall`")])
        _not_what_it_measures(setpoint, side, f"the {side} wall")
        _no_length(bound, f"follow the {side} wall")
        return self._timed(ir.MacroAction("follow_wall", (("side", side),), setpoint, span=span), bound, span)

    def follow_maze(self, children):
        _car, _follow, _maze, side, _using, setpoint, bound = children
        span = self._span(children)
        _not_what_it_measures(setpoint, side or "left", "the maze")  # the left-hand rule unless the right one is said
        _no_length(bound, "follow the maze")
        args = (("side", side),) if side == "right" else ()
        return self._timed(ir.MacroAction("follow_maze", args, setpoint, span=span), bound, span)

    def veer(self, children):
        _car, _veer, _to, side, bound = children
        span = self._span(children)
        if bound is not None and bound.unit != "s":
            raise CompileError([fail("E204", "a veer is measured in seconds", bound.span,
                                     "write e.g. `veer left for 3 seconds`")])
        return ir.Veer(side, span=span, seconds=bound.value if bound is not None else None)

    def wait(self, children):
        _car, _wait, _for, number, unit = children
        if unit != "s":
            raise CompileError([fail("E204", "a wait is measured in seconds", self._span(children),
                                     "write e.g. `wait for 2 seconds`")])
        value = _magnitude(number, unit)
        if value <= 0:
            raise CompileError([fail("E301", "a wait must last more than zero seconds", self._span(children),
                                     "use a positive time, e.g. `wait for 2 seconds`")])
        return ir.Wait(value, span=self._span(children))

    def wait_on(self, children):
        return WaitOn(self._span(children))


MAX_REPEAT = 100
_DISTANCE_TO = {"forward": "forward_distance", "backward": "back_distance", "left": "left_distance",
                "right": "right_distance"}  # the wall in that direction: the reading that measures it


def _positive(seconds: float, number) -> float:
    if seconds <= 0:
        raise CompileError([fail("E301", f"`{number.term.text}` must be greater than zero", number.term.span,
                                 "use a positive time, e.g. `for 5 seconds`")])
    return seconds


def _not_what_it_measures(setpoint, side: str, followed: str) -> None:
    """"follow the right wall using the right distance": each step measures the right distance
    and compares it with itself, so the rover never steers. The thesis stores the reading first."""
    if isinstance(setpoint, ir.Var) and setpoint.name == f"{side}_distance":
        raise CompileError([fail("E217", f"the {side} distance changes as the wall is followed: each step measures "
                                 "it again, so it cannot also be the distance to keep (the rover would never steer)",
                                 setpoint.span, f"store it first and follow with the stored value: `set the "
                                 f"measurement value to the {side} distance`, then `follow {followed} using the "
                                 "measurement value`; or give a number: `using 20 inches`")])


def _no_length(bound: ir.Number | None, followed: str) -> None:
    """"follow the left wall 20 inches away": a length after a follow is not how long it lasts
    (a time) and may be the distance to hold, so say which, never guess."""
    if bound is not None and bound.unit == "in":
        shown = f"{bound.value:g} inches"
        raise CompileError([fail("E204", f"a length after `{followed}`: a follow lasts a time, not a length",
                                 bound.span, f"to hold the wall {shown} away, write `{followed} at {shown}`; "
                                 f"for how long, `{followed} for 20 seconds`; for how far, a condition: "
                                 f"`{followed} until the forward distance is less than 30 inches`")])


def uncountable(span: Span) -> Diagnostic:
    return fail("E203", "missing information: a motion with no end cannot be counted — it goes on until the next "
                "motion, so repeating it changes nothing", span, "give it a length or a time: `move forward 1 foot twice`, "
                "`veer left for 2 seconds twice`")


def _count(token) -> int:
    term = token.term
    value = float(token.value)
    if value != int(value) or not 1 <= value <= MAX_REPEAT:
        raise CompileError([fail("E303", f"`{term.text}`: a repetition count must be a whole number from 1 to "
                                 f"{MAX_REPEAT}", term.span, "write e.g. `turn left 3 times`")])
    return int(value)


def _fmt(number: ir.Number) -> str:
    return f"{number.value:g}" + (f" {number.unit}" if number.unit else "")


def _implied_by_motion(items: list) -> list:
    """"move forward and stop 10 inches from the wall behind": driving away from it, the rover
    comes to 10 inches by getting farther, so the bare distance reads `at least`, not `at most`
    (which would end at once, or never). Only for the drive the condition ends, in its sentence:
    the one before it, or for a loop's head that starts the sentence ("until you hit the wall,
    keep backing up") the first motion of its body."""
    out, away, moved = [], None, False
    for k, item in enumerate(items):
        action = item.action if isinstance(item, Keep) else item
        if isinstance(action, (*MOTIONS, ir.Repeat)):  # (a count repeats a motion that ends by itself)
            away, moved = receded_from(action), True
        elif isinstance(item, Head) and item.condition is not None:
            # (a sentence's `when C, A` does A after C: the drive under way while it waits came before)
            drive = away if moved else _first_drive(items[k + 1:]) if item.kind in ("until", "while") else None
            if drive and item.kind in ("until", "when"):
                item = dataclasses.replace(item, condition=receding(item.test, drive))
            elif drive == "forward_distance" and item.kind == "while":  # "while you have not hit the wall, back up"
                item = dataclasses.replace(item, condition=ir.hit_behind(item.test))
        out.append(item)
    return out


def _first_drive(body: list) -> str | None:
    """What the first motion of a loop's body drives away from (None: no drive comes first)."""
    for item in body:
        if isinstance(item, Head):
            return None
        inner = _inner(item)
        if isinstance(inner, ir.Repeat):  # (a count of several actions: the first of them)
            inner = inner.body[0] if inner.body else None
        if isinstance(inner, MOTIONS):
            return receded_from(inner)
    return None


MOTIONS = (ir.Move, ir.Turn, ir.Veer)


BARE_DIRECTIONS = {ir.Turn: ("left", "right", "around"), ir.Move: ("forward", "backward"),
                   ir.Pan: ("left", "right", "up", "down"), ir.Veer: ("left", "right")}  # what each verb can repeat


def _verbs_for_bare_directions(items: list, previous=None) -> list:
    """"turn left, then right": a direction with no verb takes the verb of the action before it;
    "Turn left. Then right.": at a sentence's start after `then` (`and`), the last motion of the
    sentence before (`previous`)."""
    builder = _Builder()
    out: list = []
    last = previous if items and isinstance(items[0], Sep) else None
    for item in items:
        if isinstance(item, Bare):
            kind = type(last) if last is not None else _unsaid_verb(item)
            direction = item.direction
            fits = _fits(kind, item)
            if not fits and last is not None and item.bound is not None and _fits(_unsaid_verb(item), item):
                kind, fits, last = _unsaid_verb(item), True, None  # "turn left, then forward 2 feet": a drive
            if not fits:
                verb = {ir.Turn: "turn", ir.Move: "move", ir.Pan: "pan", ir.Veer: "veer"}.get(type(last), "")
                why = f"the motion before it (`{verb} {last.direction}`) cannot go {direction}" if last is not None \
                    else f"no motion before it goes {direction}"
                verbs = {"forward": "`move forward`", "backward": "`move backward`", "around": "`turn around`",
                         "up": "`pan the camera up`", "down": "`pan the camera down`"}.get(
                    direction, f"`turn {direction}` or `pan the camera {direction}`")
                raise CompileError([fail("E203", f"missing information: `{direction}` has no verb, and {why}", item.span,
                                         f"say the verb, e.g. {verbs}")])
            extent = _extent(last) if item.bound is None and direction != "around" else None
            if extent is not None:
                # "move forward 10 inches and back": as far back, or on and on? nlgraph does not guess
                raise CompileError([_as_much_again(direction, extent, item.span)])
            if kind is ir.Turn and item.bound is not None and default_turn(last):
                # "turn left, then right 45 degrees": both 45°, or the default 90° first? (so after a
                # sentence's end: "Turn left. Then right 45 degrees.")
                said, amount = ("angle", f"{item.bound.value:g} degrees") if item.bound.unit == "deg" else \
                    ("duration", f"for {item.bound.value:g} seconds")
                raise CompileError([fail("E203", f"missing information: `turn {last.direction}` has no {said}, but the "
                                         f"turn after it has one ({amount}): is it the same?", last.span.to(item.span),
                                         f"say each, e.g. `turn {last.direction} {amount}, then {direction} {amount}`, "
                                         f"or `turn {last.direction} 90 degrees, then {direction} {amount}`")])
            if kind is ir.Turn:
                item = builder._turn(Word(direction), item.bound, item.span)
            elif kind is ir.Move:
                item = builder._move(direction, item.bound, item.span)
            elif kind is ir.Pan:
                item = ir.Pan(direction, span=item.span)
            else:
                item = ir.Veer(direction, span=item.span)
        inner = _inner(item)
        if isinstance(inner, (ir.Move, ir.Turn, ir.Veer, ir.Pan)):
            last = inner
        out.append(item)
    return out


def _fits(kind, bare: Bare) -> bool:
    """Whether a verb of this kind can take the bare direction (with its amount, if any)."""
    return kind is not None and bare.direction in BARE_DIRECTIONS.get(kind, ()) and (
        bare.bound is None or kind in (ir.Turn, ir.Move))


def last_motion(items: list):
    """The last motion a sentence's items say (one kept up or counted too), or None."""
    found = None
    for item in items:
        inner = _inner(item)
        if isinstance(inner, (ir.Move, ir.Turn, ir.Veer, ir.Pan)):
            found = inner
    return found


def _unsaid_verb(bare: Bare) -> type | None:
    """The verb of a direction that starts a sentence, where none comes before it: a drive for
    `forward 2 seconds`, `backward 1 foot`, a turn for `left 90 degrees`. A side with no angle gets
    none: `Right, now turn left` is no turn to the right."""
    if bare.direction in ("forward", "backward"):
        return ir.Move
    if bare.direction in ("left", "right") and bare.bound is not None and bare.bound.unit == "deg":
        return ir.Turn
    return None


_GO_BACK = re.compile(r"\b(?:go|goes|going|went|drive|drives|driving|drove|move|moves|moving|head|heads|heading) back$")


def _back_as_far(items: list, previous, source: Source) -> None:
    """"Move forward 2 feet, then go back" (or "… 2 feet. Go back."): as far back, or on and on?
    Refused as "move forward 10 inches and back" is; `back up`, `move backward` say a reverse, and
    a loop's condition in the sentence ends it ("go back until you hit the wall")."""
    if any(isinstance(item, Head) and item.kind in ("until", "while") for item in items):
        return
    last = previous
    for item in items:
        if isinstance(item, ir.Move) and item.direction == "backward" and item.seconds is None and \
                item.inches is None and _GO_BACK.search(source.text[item.span.start:item.span.end].lower()):
            extent = _extent(last) if isinstance(last, ir.Move) and last.direction == "forward" else None
            if extent is not None:
                raise CompileError([_as_much_again(source.text[item.span.start:item.span.end], extent, item.span,
                                                   ", or `move backward until …` for a reverse with its own end")])
        if isinstance(item, (ir.Move, ir.Turn, ir.Veer, ir.Pan)):
            last = item


def _as_much_again(said: str, extent: tuple[str, str], span: Span, other: str = "") -> Diagnostic:
    """E203 for a motion with no amount after one with an amount ("… 10 inches and back"): the same again?"""
    what, amount = extent
    return fail("E203", f"missing information: `{said}` has no {what}, but the motion before it has one ({amount}): "
                "is it the same?", span, f"say it, e.g. `{said} {amount}`{other}")


def _extent(motion) -> tuple[str, str] | None:
    """What bounds a motion the user measured, and how much ("distance", "10 inches"); None for a
    default turn or a motion that goes on."""
    if isinstance(motion, (ir.Move, ir.Turn, ir.Veer)) and motion.seconds is not None:
        return "duration", f"for {motion.seconds:g} seconds"
    if isinstance(motion, ir.Move) and motion.inches is not None:
        return "distance", f"{motion.inches:g} inches"
    if isinstance(motion, ir.Turn) and motion.degrees is not None and motion.direction != "around":
        return "angle", f"{motion.degrees:g} degrees"
    return None


def _pace_target(items: list, span: Span) -> int | None:
    """The item a speed phrase belongs to: the one it stands in, else the nearest before it in
    the same clause, else the nearest after it in the same clause; alone after a comma at the
    sentence's end ("move forward 2 feet, slowly"), the sentence's one action."""
    before = None
    for k, item in enumerate(items):
        boundary = isinstance(item, (Sep, Head))
        if item.span.end <= span.start:
            before = None if boundary else k
        elif item.span.start <= span.start:
            if not boundary:
                return k
        else:
            return before if before is not None or boundary else k
    if before is not None or not (items and isinstance(items[-1], Sep) and not items[-1].then):
        return before
    actions = [k for k, item in enumerate(items) if not isinstance(item, (Sep, Head))]
    return actions[0] if len(actions) == 1 else None


def _apply_paces(items: list, paces: list[tuple[float, Span]]) -> list:
    """Give each speed phrase to its motion, for that motion only."""
    for speed, span in paces:
        target = _pace_target(items, span)
        inner = _inner(items[target]) if target is not None else None
        if isinstance(inner, ir.MacroAction):  # "follow the left wall slowly": its veers and turns are its own
            said = macro_phrase(inner)
            raise CompileError([fail("E213", f"a speed word cannot go with `{said}`: it drives at the speed that is "
                                     "set", span, f"set the speed before it, e.g. `set the speed to 30. {said}`")])
        motion = inner if isinstance(inner, MOTIONS) else None
        if target is None and sum(isinstance(_inner(item), MOTIONS) for item in items) > 1:
            raise CompileError([fail("E213", "a speed word on its own after the motions of the sentence: which of them "
                                     "does it pace?", span, "put it with its motion, e.g. `move forward 2 feet "
                                     "slowly, then turn left`")])
        if target is None or motion is None:
            raise CompileError([fail("E213", "a speed word needs a motion to apply to", span,
                                     "put it with a motion, e.g. `move forward slowly` or `turn left at 30 percent`")])
        if motion.speed is not None:
            raise CompileError([fail("E213", "this motion is given two speeds", span, "say one speed")])
        items[target] = _with_motion(items[target], dataclasses.replace(motion, speed=speed))
    return items


def _inner(item):
    """The action inside a `keep` or a repetition of one action."""
    inner = item.action if isinstance(item, Keep) else item
    if isinstance(inner, ir.Repeat) and len(inner.body) == 1:
        inner = inner.body[0]
    return inner


def _with_motion(item, motion):
    if isinstance(item, Keep):
        return dataclasses.replace(item, action=motion)
    if isinstance(item, ir.Repeat):
        return dataclasses.replace(item, body=(motion,))
    return motion


def build(terms: list[KeyTerm], source: Source, sentence: Span,
          previous=None) -> tuple[list[Item], bool, list[Diagnostic]]:
    """The IR items of one sentence, whether it began with a continuation word (`also`), and
    warnings. The IR is built by the parser itself (an inline transformer). `previous` is the last
    motion of the sentence before it in its paragraph, whose verb a bare `Then right.` takes.

    The first item's span starts where the sentence starts, so "the car should move forward"
    is quoted whole rather than from its first key term."""
    terms, paces = take_paces(terms)
    (items, also), warnings = parse(terms, sentence, source, _Builder)
    if any(isinstance(item, Bare) for item in items):
        items = _verbs_for_bare_directions(items, previous)
    if paces:
        items = _apply_paces(items, paces)
    items = _implied_by_motion(items)
    _back_as_far(items, previous, source)
    if items and isinstance(items[0], Sep):
        items = items[1:]
    if items and not also:
        first = items[0]
        items[0] = dataclasses.replace(first, span=source.span(sentence.start, first.span.end))
    return items, also, warnings + notes(items, source)

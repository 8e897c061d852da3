"""What `keep` keeps up: `keep going` goes on the way the rover was going, and `keep moving
forward and turning left` keeps up both, which only a condition can end.

A KEEP with a motion that names no direction reads it from the motion before it: `keep going`
(`keep moving`, `go on`) right after `back up` goes on backward, and `keep turning` right after
`turn right` turns on to the right (in its sentence, or as the last motion of the sentences before
it in the paragraph). Read alone, the drive would go forward, which nobody said, and the turn would
have no side."""

from __future__ import annotations

from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, HEADING_MOTIONS, REFUSED, KeyTerm

_DIRECTIONS = frozenset({"FORWARD", "BACKWARD", "LEFT", "RIGHT", "AROUND"})
_GOES_ON = {"MOVE": frozenset({"BACKWARD"}), "TURN": frozenset({"LEFT", "RIGHT"}),
            "VEER": frozenset({"LEFT", "RIGHT"})}  # what a kept motion with no direction takes from the one before

Going = tuple[str, str | None]  # a motion's verb and the direction it said (None: none)


def kept_going(terms: list[KeyTerm], going: Going | None) -> list[KeyTerm]:
    """`terms` with the direction said after each directionless kept motion that follows the same
    motion going a way it can go on (`going`: the paragraph's last motion before this sentence)."""
    out: list[KeyTerm] = []
    for k, term in enumerate(terms):
        out.append(term)
        if term.type == "OTHERWISE":
            going = None  # "If C, back up. Otherwise keep going.": where the rover did not back up
        if term.type not in HEADING_MOTIONS:
            continue
        said = _direction(terms, k)
        way = going[1] if going is not None and going[0] == term.type else None
        if said is None and way is not None and way in _GOES_ON.get(term.type, ()) and _kept(terms, k):
            out.append(KeyTerm(way, way.lower(), term.span, term.text))
        else:
            going = term.type, said
    return out


def ends_going(terms: list[KeyTerm], before: Going | None) -> Going | None:
    """The sentence's last motion, as `kept_going` takes it; with no motion in it, what came before."""
    last = next((k for k in range(len(terms) - 1, -1, -1) if terms[k].type in HEADING_MOTIONS), None)
    return before if last is None else motion_of(terms, last)


def motion_of(terms: list[KeyTerm], k: int) -> Going:
    """The motion at `k` and the direction its clause says."""
    return terms[k].type, _direction(terms, k)


def _direction(terms: list[KeyTerm], k: int) -> str | None:
    """The direction the motion at `k` says in its clause: `turn left`, `turn the car left`, `turn
    to the right`, `turn 5 degrees to the left`, `go 2 feet backward`."""
    for term in terms[k + 1:]:
        if term.type == "CAMERA":
            return None  # "turn the camera left": a pan, which no kept turn of the car goes on with
        if term.type in _DIRECTIONS:
            return term.type
        if term.type in ("COMMA", "AND", "OR") or term.type in CONDITION_WORDS or term.type in ACTION_STARTS:
            return None
    return None


def _kept(terms: list[KeyTerm], k: int) -> bool:
    """The motion at `k` is kept up, said so before it: `keep going`, `the car should keep turning`
    (not the `keep` that `move 1 foot at a time` is read with, which says no more than `move`)."""
    before = k - 1 if k and terms[k - 1].type == "CAR" else k
    return before > 0 and terms[before - 1].type == "KEEP" and terms[before - 1].span.start < terms[k].span.start


_BOTH_KEPT_HELP = ("after `keep`, a second action in `-ing` is kept up too, and nothing says how often or until when: "
                   "give a count or a condition, e.g. `repeat 4 times: move forward 1 foot, turn left`, or `keep moving "
                   "forward 1 foot and turning left until the camera sees the ball`; to do it once afterwards, say "
                   "`then turn left`")


def kept_together(terms: list[KeyTerm]) -> list[KeyTerm]:
    """`keep moving forward 1 foot and turning left` is refused with no condition in the sentence:
    both are kept up, again and again (read as one drive and one turn, the `keep` would be lost)."""
    keep = 1 if terms[:1] and terms[0].type == "CAR" else 0
    if terms[keep:keep + 1] == [] or terms[keep].type != "KEEP" or any(t.type in CONDITION_WORDS for t in terms):
        return terms
    out = list(terms)
    for k in range(keep + 2, len(terms)):
        term = terms[k]
        if term.type in ACTION_STARTS and term.type != "KEEP" and term.text.lower().endswith("ing") \
                and terms[k - 1].type in ("AND", "COMMA"):
            out[k] = KeyTerm(REFUSED, _BOTH_KEPT_HELP, term.span, term.text)
    return out

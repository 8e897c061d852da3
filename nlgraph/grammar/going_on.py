"""What `keep` keeps up: `keep going` after a drive backward goes on the way the rover was going,
and `keep moving forward and turning left` keeps up both, which only a condition can end.

A KEEP with a drive that names no direction (`keep going`, `keep moving`, `go on`) reads forward
anywhere else, as `move` alone does. Right after `back up` (in its sentence, or as the last motion
of the sentences before it in the paragraph) that would turn the user's "back up, and keep going
until you hit the wall" into a drive forward, which nobody said."""

from __future__ import annotations

from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, REFUSED, KeyTerm

_MOTIONS = frozenset({"MOVE", "TURN", "VEER", "FOLLOW", "AVOID"})
_DIRECTIONS = frozenset({"FORWARD", "BACKWARD"})


def kept_backing(terms: list[KeyTerm], backing: bool) -> list[KeyTerm]:
    """`terms` with `backward` said after each directionless kept drive that follows a drive
    backward (`backing`: the paragraph's last motion before this sentence was one)."""
    out: list[KeyTerm] = []
    for k, term in enumerate(terms):
        out.append(term)
        if term.type == "OTHERWISE":
            backing = False  # "If C, back up. Otherwise keep going.": where the rover did not back up
        if term.type not in _MOTIONS:
            continue
        said = terms[k + 1].type if k + 1 < len(terms) else None
        if term.type == "MOVE" and said not in _DIRECTIONS and backing and _kept(terms, k):
            out.append(KeyTerm("BACKWARD", "backward", term.span, term.text))
        else:
            backing = term.type == "MOVE" and said == "BACKWARD"
    return out


def ends_backing(terms: list[KeyTerm], before: bool) -> bool:
    """The sentence's last motion is a drive backward; with no motion in it, what came before."""
    last = next((k for k in range(len(terms) - 1, -1, -1) if terms[k].type in _MOTIONS), None)
    if last is None:
        return before
    return terms[last].type == "MOVE" and terms[last + 1:last + 2] != [] and terms[last + 1].type == "BACKWARD"


def _kept(terms: list[KeyTerm], k: int) -> bool:
    """The drive at `k` is kept up: `keep going`, `the car should keep moving`."""
    before = k - 1 if k and terms[k - 1].type == "CAR" else k
    return before > 0 and terms[before - 1].type == "KEEP"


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

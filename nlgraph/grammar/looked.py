"""Where the pan head looks: a bare `distance`, `measure` or wall test right after a pan to a side
is that side's ("Look left and measure the distance", "Look left. If there is no wall, turn left"),
as the pan head's sensor reads the way the sentence has just turned it."""

from __future__ import annotations

from nlgraph.grammar.terms import CONDITION_WORDS, REFUSED, KeyTerm


def side_looked_at(terms: list[KeyTerm], panned_before: str | None = None) -> str | None:
    """The side a bare `distance` measured right after a pan names: "look to the right and measure
    the distance" is the right distance, since the pan head's sensor reads the way the sentence has
    just turned it; so is "Look to the right. Measure the distance." (`panned_before`: the sentence
    before ended with that pan). None anywhere else ("look left and right and measure the
    distance": which?)."""
    if not terms or terms[-1].type != "GET":
        return None
    if all(t.type in ("AND", "COMMA", "CAR") for t in terms[:-1]):  # ("Then measure the distance.")
        return panned_before
    return side_panned_last(terms[:-1])


def _pans(terms: list[KeyTerm]) -> list[int]:
    """Where these terms pan the camera ("pan the camera …", "turn the camera …", "look …")."""
    return [j for j in range(len(terms)) if terms[j].type == "PAN" or terms[j].type == "TURN" and terms[j + 1:j + 2]
            and terms[j + 1].type == "CAMERA"]


def _after_pan(terms: list[KeyTerm], pan: int) -> list[KeyTerm]:
    return [t for t in terms[pan + 1:] if t.type not in ("CAMERA", "TO", "CAR")]


def side_panned_last(terms: list[KeyTerm]) -> str | None:
    """The side the pan head faces after these terms, when their last action but measurements is
    a pan to one side ("look left and measure the left distance": still left)."""
    pans = _pans(terms)
    if not pans:
        return None
    between = _after_pan(terms, pans[-1])
    if between and between[0].type in ("LEFT", "RIGHT") and all(t.type in _MEASURING for t in between[1:]):
        return between[0].type.lower()
    return None


_MEASURING = frozenset({"AND", "COMMA", "GET", "VAR"})  # what leaves the pan head where it was


def panned_to_a_side(terms: list[KeyTerm]) -> bool:
    """Whether these terms pan the camera left or right somewhere (up, down and center leave the
    pan head's sensor facing ahead)."""
    return any([t.type for t in _after_pan(terms, j)[:1]] in (["LEFT"], ["RIGHT"]) for j in _pans(terms))


def measured_where_looked(terms: list[KeyTerm], panned_before: str | None) -> list[KeyTerm]:
    """"Look left and measure.", "Look right. Measure.": a bare `measure` right after a pan to a
    side measures that side's distance, as `measure the distance` there does."""
    for k in range(len(terms) - 1, -1, -1):
        if terms[k].type == "GET" and (k + 1 == len(terms) or terms[k + 1].type in ("COMMA", "AND")):
            side = side_looked_at(terms[:k + 1], panned_before)
            if side:
                terms[k + 1:k + 1] = [KeyTerm("VAR", f"{side}_distance", terms[k].span, terms[k].text)]
    return terms


_NOTHING_SAID = frozenset({"AND", "COMMA", "CAR"})
_WHICH_WALL_TESTED_HELP = ("the pan head may face a side here, so this wall may be the one it faces or the one ahead: say "
                    "which, e.g. `there is a wall on the left` or `there is a wall ahead`")


def walls_where_looked(terms: list[KeyTerm], panned_before: str | None) -> list[KeyTerm]:
    """"Look left. If there is no wall, turn left.", "Look right and, if there is a wall, stop.": a
    wall tested with no side right after a pan to a side is on that side, as a bare `measure` there
    measures that side's distance. Read alone it is the wall ahead: the rover would test its front
    sensor and turn to the side it had found nothing about. After pans to both sides, or a pan and
    then other actions ("Look left. Move forward until there is a wall.": the wall it reaches, or an
    end of the left wall?), it is REFUSED."""
    out = list(terms)
    for k in range(len(out) - 1, -1, -1):
        if out[k].type != "EXISTS":
            continue
        negated = out[k + 1:k + 2] != [] and out[k + 1].type == "NOT"
        if k and out[k - 1].type == "OBSTACLE":  # "a wall exists [not]"
            wall, end = k - 1, k + 1 + negated
        else:  # "there is [no] wall"
            wall = k + 1 + negated
            end = wall + 1
        if wall >= len(out) or out[wall].type != "OBSTACLE" or _side_said(out, end):
            continue
        head = next((j for j in range(k - 1, -1, -1) if out[j].type in CONDITION_WORDS), None)
        if head is None:
            continue
        said = out[:head]
        side = panned_before if all(t.type in _NOTHING_SAID for t in said) else side_panned_last(said)
        if side:
            out[end:end] = [KeyTerm(side.upper(), side, out[wall].span, out[wall].text)]
        elif panned_before or panned_to_a_side(said):  # "Look left. Move forward until there is a wall.": which?
            out[k] = KeyTerm(REFUSED, _WHICH_WALL_TESTED_HELP, out[k].span, out[k].text)
    return out


_A_DISTANCE = frozenset({"LESS", "GREATER", "ATMOST", "ATLEAST", "THAN", "NUMBER", "INCHES"})


def _side_said(terms: list[KeyTerm], k: int) -> bool:
    """Whether a direction follows at k (after a `to`, or a distance): "there is a wall to the
    left", "there is a wall within 10 inches on the left"."""
    while k < len(terms) and terms[k].type in _A_DISTANCE:
        k += 1
    k += k < len(terms) and terms[k].type == "TO"
    return k < len(terms) and terms[k].type in ("FORWARD", "BACKWARD", "LEFT", "RIGHT")

"""Key terms → key terms: the tests of walls and distances said in the ways people say them. One
test said of two sides at once ("there is a wall on the left or on the right", "the left or right
distance is less than 10 inches") is the test of each side, joined by the `and` or `or` written;
where English leaves open which (a negation of two sides) the term is REFUSED, with help. A wall
that is there within a distance ("there is a wall less than 12 inches ahead") is that side's
distance compared."""

from __future__ import annotations

from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, REFUSED, KeyTerm

SIDES = frozenset({"LEFT", "RIGHT", "FORWARD", "BACKWARD"})
_DISTANCE_OF = {"LEFT": "left_distance", "RIGHT": "right_distance", "FORWARD": "forward_distance",
                "BACKWARD": "back_distance"}
_JOINS = frozenset({"AND", "OR"})
# what ends a comparison: the next clause, the branch or the sentence
_COMPARISON_ENDS = frozenset({"COMMA", "THEN", "AND", "OR", "OTHERWISE"}) | CONDITION_WORDS | ACTION_STARTS

# what a condition's quantity or a measurement can follow
_BEFORE_A_QUANTITY = CONDITION_WORDS | {"GET", "AND", "OR", "COMMA", "NOT"}
_NEITHER_HELP = ("`no wall on the left or on the right` may mean no wall on either side or not walls on both: say "
                 "each side's test: `if there is no wall on the left and there is no wall on the right` (neither), or "
                 "`if there is no wall on the left or there is no wall on the right` (at least one side open)")


def _ends_the_test(terms: list[KeyTerm], k: int) -> bool:
    return k == len(terms) or terms[k].type in _COMPARISON_ENDS


def walls_on_two_sides(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"there is a wall on the left or [on] the right" is "there is a wall on the left or a wall on
    the right" (and so with `and`); "there is no wall on the left or right" may say neither side or
    not both: REFUSED. "… and no wall on the right" is "… and there is no wall on the right"."""
    out = list(terms)
    for k in range(len(out) - 3, 0, -1):
        if out[k].type in _JOINS and [t.type for t in out[k + 1:k + 3]] == ["NOT", "OBSTACLE"] and \
                any(t.type == "EXISTS" for t in out[:k]):
            out[k + 1:k + 1] = [KeyTerm("EXISTS", "there is", out[k + 1].span, "")]
    for k in range(len(out) - 5, -1, -1):
        if out[k].type != "EXISTS":
            continue
        wall = k + 2 if out[k + 1].type == "NOT" else k + 1
        first, join, second = wall + 1, wall + 2, wall + 3
        if out[wall].type != "OBSTACLE" or second >= len(out) or out[first].type not in SIDES or \
                out[join].type not in _JOINS or out[second].type not in SIDES or not _ends_the_test(out, second + 1):
            continue
        if out[k + 1].type == "NOT":
            out[join] = KeyTerm(REFUSED, _NEITHER_HELP, out[join].span, out[join].text)
        else:
            out[second:second] = [KeyTerm("OBSTACLE", out[wall].value, out[join].span, "")]
    return out


def distances_of_two_sides(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"the left or right distance is less than 10 inches" is "the left distance or the right
    distance is less than 10 inches" (and so with `and`, and with "the left and right distances"):
    the comparison, said once, is each side's. "Get the left and right distance" ("… the left
    distance and the right distance") measures each."""
    out = list(terms)
    for k in range(len(out) - 4, -1, -1):  # "the left and right distances": the plural names both
        side, join, second, plural = out[k:k + 4]
        if side.type in SIDES and join.type in _JOINS and second.type in SIDES and plural.type == REFUSED and \
                plural.text.lower() == "distances":
            out[k + 2:k + 4] = [KeyTerm("VAR", _DISTANCE_OF[second.type], second.span.to(plural.span),
                                        f"{second.text} {plural.text}")]
    for k in range(len(out) - 3, -1, -1):
        side, join, var = out[k:k + 3]
        if side.type not in SIDES or join.type not in _JOINS or var.type != "VAR" or \
                var.value not in _DISTANCE_OF.values() or not k or out[k - 1].type not in _BEFORE_A_QUANTITY:
            continue  # (not "… 10 inches from the left and the right distance is …": the side is the wall's)
        out[k] = KeyTerm("VAR", _DISTANCE_OF[side.type], side.span, side.text)  # (the grammar shares the comparison)
    for k in range(len(out) - 3, 0, -1):  # "get the left distance and the right distance": a get of each
        if out[k - 1].type == "GET" and out[k].type == "VAR" and out[k + 1].type == "AND" and \
                out[k + 2].type == "VAR" and _ends_the_test(out, k + 3):
            out[k + 2:k + 2] = [KeyTerm("GET", out[k - 1].value, out[k + 1].span, "")]
    return out


_COMPARISONS = {"LESS": 2, "GREATER": 2, "ATMOST": 1, "ATLEAST": 1}  # a comparison's first term: how many terms
# it has before its number ("less than", "within")


def _side_at(terms: list[KeyTerm], k: int) -> tuple[list[KeyTerm], int]:
    """The side said at terms[k] (`on the left`, `to the left`, `ahead`) and where what follows it
    starts; no side: [] and k."""
    side = k + 1 if k < len(terms) and terms[k].type == "TO" else k
    if side < len(terms) and terms[side].type in SIDES:
        return [terms[side]], side + 1
    return [], k


def walls_within(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"there is a wall less than 12 inches ahead" ("… within 10 inches on the left", "an obstacle
    closer than 10 inches") is "the wall ahead is less than 12 inches away": a comparison of that
    side's distance (the way ahead when no side is said, as `there is a wall` tests); "there is no
    wall within 10 inches" is "the wall is not within 10 inches"."""
    out = list(terms)
    for k in range(len(out) - 4, -1, -1):
        if out[k].type != "EXISTS":
            continue
        negated = out[k + 1].type == "NOT"
        wall = k + 2 if negated else k + 1
        if wall >= len(out) or out[wall].type != "OBSTACLE":
            continue
        side, j = _side_at(out, wall + 1)
        said = _COMPARISONS.get(out[j].type) if j < len(out) else None
        if said is None or said == 2 and (j + 1 >= len(out) or out[j + 1].type != "THAN"):
            continue
        number = j + said
        if number + 1 >= len(out) or out[number].type != "NUMBER" or out[number + 1].type != "INCHES":
            continue
        after = number + 2
        if not side:
            side, after = _side_at(out, after)
        if not _ends_the_test(out, after):
            continue
        said_is = KeyTerm("IS", "is", out[k].span, "")
        negation = [out[k + 1]] if negated else []
        out[k:after] = [out[wall], *side, said_is, *negation, *out[j:number + 2]]
    return out

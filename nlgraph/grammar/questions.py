"""Key terms → key terms: a yes/no question that the next sentence answers ("Can the car turn
left? If so, turn left.") is the test `check whether` asks. A question alone stays refused: it
gives no order (nlgraph/grammar/keyterms.py)."""

from __future__ import annotations

import re

from nlgraph.grammar.terms import REFUSED, KeyTerm

# what a next sentence that acts on the answer starts with
# (not `if you can,`: it tests the turn written with it, a test of its own)
_ANSWERED = re.compile(r"\s*(?:if (?:so|yes|not|no|there is|there isn't|it is|it isn't|it does|it doesn't|you do|"
                       r"you don't|it can't|it cannot|you can't|you cannot)\b|otherwise\b|else\b)", re.IGNORECASE)
_SUBJECTS = frozenset({"CAR", "CAMERA", "VAR", "BALL", "OBSTACLE"})


def answered(text: str) -> bool:
    """Whether a sentence starts by acting on the answer to a question asked just before it."""
    return _ANSWERED.match(text) is not None


def asked(terms: list[KeyTerm], text: str) -> list[KeyTerm] | None:
    """The test a yes/no question asks, as `check whether` says it, or None when these terms are no
    question of a form read here: `Can the car turn left?` (`Could`, `Can you …?`), `Is there a
    wall ahead?`, `Is the left distance more than 30 inches?`, `Is the ball visible?`, `Do you see
    the ball?`, `Does the camera see the ball?`."""
    if len(terms) < 3 or terms[-1].type != REFUSED or terms[-1].text != "?":
        return None
    body, first = terms[:-1], terms[0]
    words = text.lower().split()
    check = KeyTerm("IF", "check whether", first.span, first.text)
    if first.type == "CAN" and body[1].type in _SUBJECTS:  # "Can the car turn left?"
        return [check, body[1], first, *body[2:]]
    if words[:2] in (["can", "you"], ["could", "you"]) and first.type != "CAN":  # "can you" is filler
        return [check, KeyTerm("CAN", "can", first.span, first.text), *body]
    if first.type == "IS" and words[1:2] == ["there"]:  # "Is there a wall ahead?"
        return [check, KeyTerm("EXISTS", "there is", first.span, first.text), *body[1:]]
    if first.type == "IS" and body[1].type == "CAN":  # "Are you able to turn left?"
        return [check, *body[1:]]
    if first.type == "IS" and body[1].type in _SUBJECTS:  # "Is the left distance more than 30 inches?"
        return [check, body[1], first, *body[2:]]
    if first.type == REFUSED and first.text.lower() in ("do", "does"):  # "Do you see the ball?"
        return [check, *body[1:]]
    return None

"""`after` and `before` between actions: the actions in the order they happen (thesis §4.2.1's
key terms in, key terms out, as nlgraph/grammar/rewrite.py's readings; this one also looks at the
motion the sentence before ended with)."""

from __future__ import annotations

from nlgraph.grammar.going_on import Going, motion_of
from nlgraph.grammar.terms import CONDITION_WORDS, HEADING_MOTIONS, REFUSED, KeyTerm, action_at

_ORDER_HELP = ("nlgraph runs the actions in the order they are written: say them in the order they happen, e.g. "
               "`move forward for 2 seconds, then turn left`")
_WHICH_ACTION_HELP = ("`{word}` here may be for the first action after the comma alone or for all of them: write the steps "
                      "in the order they happen, e.g. `move forward for 2 seconds, then turn left and stop`")
_MID_SENTENCE_HELP = ("in mid-sentence `{word}` may order the action just before it or all of them, and what follows its "
                      "own action may belong to either: write the steps in the order they happen, e.g. `move forward for 2 "
                      "seconds, then turn left and stop`")
_NOT_IN_AN_ORDERED_PART = CONDITION_WORDS | {"OTHERWISE", "ALSO", "REPEAT", "COUNT", "TIMES", "KEEP", "REFUSED"}


def _one_action(part: list[KeyTerm]) -> bool:
    """Whether these terms are a single action: no second one joined by a comma or `and`."""
    return not any(t.type in ("COMMA", "AND") and action_at(part, k + 1) for k, t in enumerate(part))


def in_the_order_they_happen(terms: list[KeyTerm], going_before: Going | None = None) -> list[KeyTerm]:
    """"After moving forward for 2 seconds, turn left", "Turn left after you move forward 2 feet",
    "Before turning left, move forward 2 feet", "Move forward before turning left": the actions in
    the order they happen, joined by `then`. Read only around plain actions (no condition, count or
    branch in either part), where a reordered part is one action (in "Turn left and stop after moving
    forward" the `after` may belong to the stop alone), and where a part after the word in mid-sentence
    is one action (in "Turn left after moving forward, then stop" the stop is the turn's sequel, not
    the drive's). A part said with the word that does again what the sentence before ended with
    ("Turn left. After turning left, move forward") may say that motion again or ask for another, so
    it is refused too. Anything else is an error that says to write the steps in order."""
    if not {"BEFORE", "WHEN"} & {t.type for t in terms}:
        return terms
    marks = [k for k, t in enumerate(terms) if t.type == "BEFORE" or t.type == "WHEN" and t.text.lower() == "after"]
    if len(marks) == 1 and action_at(terms, marks[0] + 1):
        k = marks[0]
        word = terms[k]
        then = KeyTerm("AND", "then", word.span, word.text)
        after = word.type == "WHEN"
        if k == 0:
            comma = next((j for j, t in enumerate(terms) if t.type == "COMMA"), None)
            said, main = (terms[1:comma], terms[comma + 1:]) if comma else ([], [])
            first, last = (said, main) if after else (main, said)
            reordered = not after
        else:  # the part after the word runs to the sentence's end: one action, or what follows may be the main part's
            main, said = terms[:k], terms[k + 1:]
            if main and main[-1].type == "COMMA":
                main = main[:-1]
            first, last = (said, main) if after else (main, said)
            reordered = after
        parts_plain = first and last and action_at(first, 0) and action_at(last, 0) and \
            not _NOT_IN_AN_ORDERED_PART & {t.type for t in first + last}
        trailing_alone = k == 0 or _one_action(said) and main[-1].type != "AND"
        restated = _restates(said, going_before)
        if parts_plain and trailing_alone and not restated and (not reordered or _one_action(main)):
            return [*first, then, *last]
        help = _RESTATED_HELP.format(said=restated) if parts_plain and trailing_alone and restated else \
            _ORDER_HELP if not parts_plain else _WHICH_ACTION_HELP.format(word=word.text.lower()) if k == 0 else \
            _MID_SENTENCE_HELP.format(word=word.text.lower())
        return [*terms[:k], KeyTerm(REFUSED, help, word.span, word.text), *terms[k + 1:]]
    return [KeyTerm(REFUSED, _ORDER_HELP, t.span, t.text) if t.type == "BEFORE" else t for t in terms]


_RESTATED_HELP = ("`{said}` may say again the motion the sentence before ended with, or ask for another one: say each "
                  "motion once, in the order they happen, e.g. `turn left, then move forward 2 feet`")


def _restates(said: list[KeyTerm], going_before: Going | None) -> str | None:
    """The written motion of `said` when it is of the kind (and way, when it says one) of the motion
    the sentence before ended with; None otherwise."""
    k = next((j for j, t in enumerate(said) if t.type in HEADING_MOTIONS), None)
    if k is None or going_before is None:
        return None
    kind, direction = motion_of(said, k)
    if kind != going_before[0] or direction is not None and going_before[1] is not None and direction != going_before[1]:
        return None
    return " ".join(t.text for t in said[k:k + 2] if t.text).lower()

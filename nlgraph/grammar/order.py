"""`after` and `before` between actions: the actions in the order they happen (thesis §4.2.1's
key terms in, key terms out, as nlgraph/grammar/rewrite.py's readings; this one also looks at the
motion the sentence before ended with)."""

from __future__ import annotations

from nlgraph.grammar.going_on import Going, motion_of
from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, HEADING_MOTIONS, REFUSED, KeyTerm, action_at, said_in_ing

_ORDER_HELP = ("nlgraph runs the actions in the order they are written: say them in the order they happen, e.g. "
               "`move forward for 2 seconds, then turn left`")
_WHICH_ACTION_HELP = ("`{word}` here may be for the first action after the comma alone or for all of them: write the steps "
                      "in the order they happen, e.g. `move forward for 2 seconds, then turn left and stop`")
_MID_SENTENCE_HELP = ("in mid-sentence `{word}` may order the action just before it or all of them, and what follows its "
                      "own action may belong to either: write the steps in the order they happen, e.g. `move forward for 2 "
                      "seconds, then turn left and stop`")
_STOPS_HELP = ("`{word}` with a stop may mean once the rover has come to rest (a wait nlgraph does not guess) or a stop "
               "now: write the steps in the order they happen, e.g. `move forward until the forward distance is less than "
               "10 inches, then turn left`")
_NOT_IN_AN_ORDERED_PART = CONDITION_WORDS | {"OTHERWISE", "ALSO", "REPEAT", "COUNT", "TIMES", "KEEP", "REFUSED"}


def _one_action(part: list[KeyTerm]) -> bool:
    """Whether these terms are a single action: no second one joined by a comma or `and`."""
    return not any(t.type in ("COMMA", "AND") and action_at(part, k + 1) for k, t in enumerate(part))


def in_the_order_they_happen(terms: list[KeyTerm], text: str, going_before: Going | None = None) -> list[KeyTerm]:
    """"After moving forward for 2 seconds, turn left", "Turn left after you move forward 2 feet",
    "Before turning left, move forward 2 feet", "Move forward before turning left": the actions in
    the order they happen, joined by `then`. Read only around plain actions (no condition, count or
    branch in either part), where a reordered part is one action (in "Turn left and stop after moving
    forward" the `after` may belong to the stop alone), and where a part after the word in mid-sentence
    is one action (in "Turn left after moving forward, then stop" the stop is the turn's sequel, not
    the drive's). A part said with the word that does again what the sentence before ended with
    ("Turn left. After turning left, move forward") may say that motion again or ask for another, so
    it is refused too, and so is a part that is no clause English puts after the word (`after turning
    left`, `after you turn left`, `after the car turns left`; not "turn left; before stop"). Anything
    else is an error that says to write the steps in order. `text` is the mission's."""
    if not {"BEFORE", "WHEN"} & {t.type for t in terms}:
        return terms
    marks = [k for k, t in enumerate(terms) if t.type == "BEFORE" or t.type == "WHEN" and t.text.lower() == "after"]
    if len(marks) != 1 or not action_at(terms, marks[0] + 1):
        return [KeyTerm(REFUSED, _ORDER_HELP, t.span, t.text) if t.type == "BEFORE" else t for t in terms]
    k = marks[0]
    word = terms[k]
    after = word.type == "WHEN"
    if k == 0:  # "After A, B", "Before A, B": A runs to the first comma
        comma = next((j for j, t in enumerate(terms) if t.type == "COMMA"), len(terms))
        said, main = terms[1:comma], terms[comma + 1:]
        # (in the written order, the comma stays between them, so every span stays in order)
        joined = [*said, terms[comma], *main] if after and main else [*main, _then(word), *said]
    else:  # "B after A", "B before A": A runs to the sentence's end
        main, said = terms[:k], terms[k + 1:]
        main = main[:-1] if main[-1].type == "COMMA" else main
        joined = [*said, _then(word), *main] if after else [*main, _then(word), *said]
    problem = _why_not(main, said, reordered=after == (k > 0), mid_sentence=k > 0, word=word, text=text,
                       going_before=going_before)
    if problem is None:
        return joined
    return [*terms[:k], KeyTerm(REFUSED, problem, word.span, word.text), *terms[k + 1:]]


_SUBJECTS = frozenset({"you", "we", "i", "it"})


def _a_clause(word: KeyTerm, said: list[KeyTerm], text: str) -> bool:
    """Whether what follows `after`/`before` is a clause English puts there: a verb in -ing
    (`after turning left`), or one with its subject (`after you turn left`, `after the car turns left`;
    after `it` the verb agrees with it, or `before it stop` is `before it, stop`, the order reversed)."""
    if said[0].type == "CAR":
        return True
    verb = said[0]
    between = text[word.span.end:verb.span.start].lower().split()
    if between == ["it"] and not verb.text.lower().split()[0].endswith(("s", "ed")):
        return False
    return said_in_ing(verb) or bool(between) and set(between) <= _SUBJECTS


def _then(word: KeyTerm) -> KeyTerm:
    return KeyTerm("AND", "then", word.span, word.text)


def _why_not(main: list[KeyTerm], said: list[KeyTerm], reordered: bool, mid_sentence: bool, word: KeyTerm, text: str,
             going_before: Going | None) -> str | None:
    """Why the two parts cannot be read in the order they happen (the help of the error), or None."""
    terms = main + said
    said_word = word.text.lower()
    if not main or not said or not action_at(main, 0) or not action_at(said, 0) or _NOT_IN_AN_ORDERED_PART & \
            {t.type for t in terms} or not _a_clause(word, said, text):
        return _ORDER_HELP
    if reordered and any(t.type in ("PACE", "USING") for t in terms):
        return _ORDER_HELP  # (a speed goes with the motion it is written next to: nlgraph/ir/build.py)
    if word.type == "WHEN" and _verb(said).type == "STOP":
        return _STOPS_HELP.format(word=said_word)  # "after the car stops": when it stops, not a stop
    if mid_sentence and (not _one_action(said) or main[-1].type == "AND"):
        return _MID_SENTENCE_HELP.format(word=said_word)
    if reordered and not _one_action(main):
        return _WHICH_ACTION_HELP.format(word=said_word)
    restated = _restates(said, going_before)
    return _RESTATED_HELP.format(said=restated) if restated else None


def _verb(part: list[KeyTerm]) -> KeyTerm:
    return part[1] if part[0].type == "CAR" else part[0]


_RESTATED_HELP = ("`{said}` may say again the motion the sentence before ended with, or ask for another one: say each "
                  "motion once, in the order they happen, e.g. `turn left, then move forward 2 feet`")


def _restates(said: list[KeyTerm], going_before: Going | None) -> str | None:
    """The written motion of `said` when it is of the kind (and way, when it says one) of the motion
    the sentence before ended with; None otherwise."""
    k = next((j for j, t in enumerate(said) if t.type in HEADING_MOTIONS), None)
    if k is None or going_before is None:
        return None
    kind, direction, _, _ = motion_of(said, k)
    if kind != going_before[0] or direction is not None and going_before[1] is not None and direction != going_before[1]:
        return None
    return " ".join(t.text for t in said[k:k + 2] if t.text).lower()


_AT_THE_SAME_TIME_HELP = ("`{said}` after a comma may say what the rover does while it does the action before it, or what it "
                          "does next, and the rover does one action at a time: write the next step with `then` (`move "
                          "forward 2 feet, then turn left`), or one action that says both (`veer left`, `follow the left "
                          "wall`, `move forward until …`)")


def _a_word_between(terms: list[KeyTerm], text: str) -> bool:
    """Whether a word other than `the` stands between these terms in the text (`start` in "…, start
    moving forward": no key term, yet the -ing is its object)."""
    return any(set(text[a.span.end:b.span.start].lower().split()) - {"the"} for a, b in zip(terms, terms[1:], strict=False))


_CLAUSE_ENDS = frozenset({"COMMA", "AND", "OTHERWISE"})


def _in_a_condition(terms: list[KeyTerm], k: int) -> bool:
    """Whether terms[k] is in a condition's clause (`if the car can turn left, …`)."""
    opening = next((j for j in range(k - 1, -1, -1) if terms[j].type in CONDITION_WORDS or terms[j].type in _CLAUSE_ENDS),
                   None)
    return opening is not None and terms[opening].type in CONDITION_WORDS


def at_the_same_time(terms: list[KeyTerm], text: str) -> list[KeyTerm]:
    """"Move forward, turning left", "drive forward, following the left wall", "turn left, moving
    forward 1 foot": an action in -ing right after a comma says what the rover does while it does
    the action before it (an arc, a wall follow, a turn on the move), or else what it does next,
    and read as the next step it would run another program: refused. Not after an action in -ing
    itself (a list of steps: "moving forward 2 feet, turning left and stopping"), not a stop (the
    motion's end: `, stopping if C` is read as `until C` by rewrite.py), and not after the action
    of a condition (`if the car can turn left, …`), nor after a word that makes the -ing its object
    ("…, start moving forward"). `text` is the mission's."""
    if not any(t.type == "COMMA" for t in terms):
        return terms
    out = list(terms)
    for k in range(len(out) - 1):
        verb = next((j for j in range(k + 1, len(out)) if out[j].type not in ("CAR", "PACE")), len(out) - 1)
        if out[k].type != "COMMA" or out[verb].type not in ACTION_STARTS or out[verb].type == "STOP" \
                or not said_in_ing(out[verb]) or _a_word_between(out[k:verb + 1], text):
            continue
        before = next((j for j in range(k - 1, -1, -1) if out[j].type in ACTION_STARTS), None)
        if before is None or said_in_ing(out[before]) or _in_a_condition(out, before):
            continue
        out[verb] = KeyTerm(REFUSED, _AT_THE_SAME_TIME_HELP.format(said=out[verb].text), out[verb].span, out[verb].text)
    return out

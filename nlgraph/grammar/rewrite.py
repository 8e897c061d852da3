"""Key terms → key terms: readings of a whole sentence's terms that no single word decides (thesis
§4.2.1: the key terms are the program). Each rewrite names the English it reads; none drops a term
that carries meaning, and one that cannot be read safely becomes a REFUSED term, an error with help.
"""

from __future__ import annotations

from nlgraph.grammar.amounts import between, compound_amounts, or_more, shared_unit
from nlgraph.grammar.sides import distances_of_two_sides, walls_on_two_sides, walls_within
from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, REFUSED, KeyTerm, action_at, said_in_ing
from nlgraph.grammar.whichever import amount_or_condition, but_stop_if, condition_or_time, whichever_first
from nlgraph.vocabulary import SETTABLE


def rewrite(terms: list[KeyTerm]) -> list[KeyTerm]:
    """The sentence's terms with every reading below applied, in this order; a reading runs only
    when the sentence has a term it starts from (most sentences need none of them)."""
    kinds = {t.type for t in terms}
    for reading, needs in _READINGS:
        if kinds & needs:
            terms = reading(terms)
            kinds = {t.type for t in terms}
    return terms


_ELIDED = frozenset({"NOT", "IS", "CAN", "EXISTS"})  # (EXISTS: "if there isn't,")
# the test asked just before, said again with nothing to test: `if so` (not `if you can,`, which tests
# the turn written with it: "If you can, turn left")
_SAID_SO = frozenset({"IS", "EXISTS"})


def _if_not(terms: list[KeyTerm]) -> list[KeyTerm]:
    """`if not` before a condition is `unless` ("if not the camera sees the ball, …"); before an
    action, or a comma, it is `otherwise` ("… if not, turn right", "if not turn right"), and so is
    a negation with nothing to negate: "If you do not, turn left", "if it can't, turn right", "if there
    isn't, move forward"; at a sentence's start the same with no negation is `if so` ("If there is,
    turn right", "If you do, stop")."""
    terms = list(terms)
    for k in range(len(terms) - 1, -1, -1):  # from the end, so a replacement leaves the indices before it alone
        if terms[k].type != "IF":
            continue
        last = next((j for j in range(k + 1, len(terms)) if terms[j].type == "COMMA"), None)
        if last is None:
            continue
        negated = [t.type for t in terms[k + 1:last] if t.type != "CAR"]
        # "if you don't,", "if it isn't,", "if it can't," (one negation: "if it isn't not," says it is)
        if negated.count("NOT") == 1 and set(negated) <= _ELIDED:
            terms[k:last] = [KeyTerm("OTHERWISE", "otherwise", terms[k].span.to(terms[last - 1].span), terms[k].text)]
        elif k == 0 and set(negated) <= _SAID_SO:  # "If there is, turn right", "If you do, stop", "If it is, …"
            terms[k:last] = [KeyTerm("ALSO", "if so", terms[k].span.to(terms[last - 1].span), terms[k].text)]
    for k, term in enumerate(terms):
        if term.type != "UNLESS" or term.value != "if not":
            continue
        if k + 1 == len(terms) or action_at(terms, k + 1):
            terms[k] = KeyTerm("OTHERWISE", "otherwise", term.span, term.text)
    return terms


_REPEAT_THEN_HELP = ("what follows the condition could be repeated too, or come after the repeat: end the sentence "
                     "after the condition and write what follows in the next one (`repeat turning left and moving "
                     "forward 1 foot until the camera sees the ball. Stop.`)")


def _repeat_until(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"repeat until C: A" and "repeat while C, A" are the loop "until C, A" / "while C, A": the
    condition says how often, so the `repeat` adds nothing. "Repeat turning right 5 degrees until
    C" says it after the action, as "repeatedly turn right 5 degrees until C" does (no count); with
    several actions ("repeat moving forward 1 inch and getting the left distance until C", and so
    with `keep`: "keep measuring the left distance and moving forward while C") it repeats them all:
    "until C, A and B", when nothing follows the condition."""
    end = next((k for k, t in enumerate(terms) if t.type in ("UNTIL", "WHILE")), None)
    if len(terms) > 2 and terms[0].type in ("REPEAT", "KEEP") and terms[1].type in ACTION_STARTS \
            and end is not None and not any(t.type == "COUNT" for t in terms) and terms[end - 1].type != "WAIT":
        # (not "keep moving forward and wait until C": the condition is the wait's own)
        if sum(t.type in ACTION_STARTS for t in terms[1:end]) > 1:
            if _goes_on_after(terms, end):  # "…, then stop", "… and stop": in the loop, or after it?
                return [KeyTerm(REFUSED, _REPEAT_THEN_HELP, terms[0].span, terms[0].text), *terms[1:]]
            return [*terms[end:], KeyTerm("COMMA", ",", terms[end].span, ","), *terms[1:end]]
        if terms[0].type == "REPEAT":  # ("keep moving forward until C" is the motion and a wait: blocks.py)
            return [KeyTerm("REPEATEDLY", terms[0].text, terms[0].span, terms[0].text), *terms[1:]]
    out = []
    for k, t in enumerate(terms):
        if t.type == "REPEAT" and k + 1 < len(terms) and terms[k + 1].type in ("UNTIL", "WHILE"):
            if sum(before.type in ACTION_STARTS for before in terms[:k]) > 1:  # "A, B, and repeat until C"
                out.append(KeyTerm(REFUSED, _REPEAT_WHICH_HELP.format(t.text.lower()), t.span, t.text))
            continue  # "turn left and repeat until C": the turn, kept up until C
        out.append(t)
    return out


_REPEAT_WHICH_HELP = ("after two actions, `{}` could repeat the last or all of them: say it with a loop, e.g. "
                      "`until the camera sees the ball, move forward 1 foot, turn left`, or give the repeated action a "
                      "sentence of its own")


def _goes_on_after(terms: list[KeyTerm], start: int) -> bool:
    """Whether the sentence says more after the condition that starts at `start`: a comma, or an
    `and`/`then` followed by an action ("until C and stop"); `and` between conditions is not."""
    return any(t.type == "COMMA" or t.type == "AND" and action_at(terms, k + 1)
               for k, t in enumerate(terms[start:], start))


def _count_first(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Four times, move forward 1 foot and turn left" is "repeat 4 times: …": a count that opens
    the sentence, before a comma, is a repeat's head, and its body runs to the sentence's end; alone
    ("3 times:", "Twice"), the lines indented under it are the body."""
    if terms and terms[0].type == "COUNT" and (len(terms) == 1 or terms[1].type == "COMMA"):
        return [KeyTerm("REPEAT", "repeat", terms[0].span, terms[0].text), *terms]
    return terms


_REPEATEDLY_HELP = ("nlgraph runs nothing without an end: say until when or how many times, e.g. `turn right 5 "
                    "degrees repeatedly until the camera sees the ball` or `turn right 5 degrees 3 times`")


_REPEATEDLY_WHICH_HELP = ("after two actions, `repeatedly` could repeat the last or both: give the repeated action a "
                          "sentence of its own (`turn left. move forward 1 inch repeatedly until …`), or say it with "
                          "a loop: `until the forward distance is less than 10 inches, turn left, move forward 1 inch`")


def _condition_then_repeat(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Until C, do the following:" and "While C, repeat:" head a block as "until C:" does; so does
    "If C, do the following:" (an `if` does it once: "If C, repeat:" is left to the grammar). The
    body may follow on the same line: "Until C, repeat: A, B" is "until C: A, B"."""
    if not terms or terms[0].type not in CONDITION_WORDS:
        return terms
    colon = next((k for k, t in enumerate(terms) if t.type == "COMMA" and t.text == ":"), None)
    if colon is not None and colon > 3 and terms[colon - 1].type == "REPEAT" and terms[colon - 2].type == "COMMA" \
            and not any(t.type == "COMMA" for t in terms[1:colon - 2]) \
            and (terms[0].type in ("WHILE", "UNTIL") or terms[colon - 1].text.lower().startswith("do ")):
        return terms[:colon - 2] + terms[colon:]
    return terms


def _do_the_following(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Do the following:" with no count and no condition says only that the steps come next: they
    run once, as after "If C, do the following:" ("Do the following 3 times:" repeats them). With
    nothing after its colon the sentence is a list's introduction (nlgraph/compiler.py)."""
    k = 1 if terms and terms[0].type == "CAR" else 0
    if len(terms) > k + 1 and terms[k].type == "REPEAT" and terms[k].text.lower().startswith(("do ", "does ")) \
            and terms[k + 1].type == "COMMA" and not any(t.type == "COUNT" for t in terms[k + 2:k + 3]):
        return terms[k + 2:] or [terms[k + 1]]
    return terms


_SUBJECTS = frozenset({"CAMERA", "BALL", "VAR", "CAR", "OBSTACLE"})
_VERBS_AFTER_TO = frozenset({"SEE", "IS", "HIT", "CAN"})


def _wait_for_to(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"wait for the camera to see the ball", "wait for the front distance to be less than 10
    inches" are `wait until` the condition the infinitive states; "wait for the ball", with none,
    waits until the camera sees it."""
    out = list(terms)
    for k in range(len(out) - 2):
        if [t.type for t in out[k:k + 3]] == ["WAIT", "FOR", "BALL"] and \
                (k + 3 == len(out) or out[k + 3].type in ("COMMA", "AND", "THEN")):
            return [*out[:k + 1], KeyTerm("UNTIL", "until", out[k + 1].span, out[k + 1].text),
                    KeyTerm("SEE", "see", out[k + 1].span, ""), *out[k + 2:]]
    for k in range(len(out) - 3):
        if out[k].type == "WAIT" and out[k + 1].type == "FOR" and out[k + 2].type in _SUBJECTS:
            to = next((j for j in range(k + 3, min(k + 6, len(out) - 1)) if out[j].type == "TO"), None)
            if to is not None and out[to + 1].type in _VERBS_AFTER_TO:
                until = KeyTerm("UNTIL", "until", out[k + 1].span, out[k + 1].text)
                out = out[:k + 1] + [until] + out[k + 2:to] + out[to + 1:]
                break
    return out


_COUNT_AFTER_A_COMMA_HELP = ("a count set off by a comma could repeat the last action or all of them: to repeat them "
                             "all, put the count first (`repeat {n}, {actions}`); for the last alone, write the count "
                             "right after it, without the comma")


def _count_after_a_comma(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Move forward 1 foot, 3 times." counts its one action, as without the comma; "Turn left 90
    degrees and move forward 1 foot, 4 times." could count the last or both: refused, with how to
    say either. (A sentence with a condition is left to the grammar.)"""
    if len(terms) < 3 or terms[-1].type != "COUNT" or terms[-2].type != "COMMA" \
            or any(t.type in CONDITION_WORDS for t in terms):
        return terms
    actions = sum(t.type in ACTION_STARTS for t in terms[:-2])
    if actions == 1:
        return terms[:-2] + terms[-1:]
    said = " ".join(t.text for t in terms[:-2])
    help_text = _COUNT_AFTER_A_COMMA_HELP.format(n=terms[-1].text, actions=said[:1].lower() + said[1:])
    return terms[:-1] + [KeyTerm(REFUSED, help_text, terms[-1].span, terms[-1].text)]


def _repeatedly(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"turn right 5 degrees repeatedly until C" (`over and over`, `again and again`) is "keep
    turning right 5 degrees until C": the action the sentence has just begun, kept up until the
    condition; "repeatedly turn right 5 degrees until C" too. Without a condition right after the
    action it is REFUSED (how many times?), and after another action too (the last, or both?)."""
    out = list(terms)
    for k in range(len(out) - 1, -1, -1):
        if out[k].type != "REPEATEDLY":
            continue
        if 0 < k < len(out) - 2 and out[k - 1].type == out[k + 1].type == "COMMA" and out[k + 2].type in ("UNTIL", "WHILE"):
            del out[k + 1], out[k - 1]  # "turn right 5 degrees, again and again, until C": an aside
            k -= 1
        if k == 0:  # "repeatedly turn right 5 degrees until C"
            end = next((j for j, t in enumerate(out) if t.type in ("UNTIL", "WHILE")), None)
            several = end is not None and sum(t.type in ACTION_STARTS for t in out[1:end]) > 1
            meaning = (REFUSED, _REPEATEDLY_HELP) if end is None else (REFUSED, _REPEATEDLY_WHICH_HELP) if several \
                else ("KEEP", "keep")
            out[k] = KeyTerm(*meaning, out[k].span, out[k].text)
            continue
        start = next((j for j in range(k - 1, -1, -1) if out[j].type in ACTION_STARTS), None)
        if start is None or k + 1 >= len(out) or out[k + 1].type not in ("UNTIL", "WHILE") or \
                any(t.type in ("COMMA", "AND", "KEEP") for t in out[start:k]):
            out[k] = KeyTerm(REFUSED, _REPEATEDLY_HELP, out[k].span, out[k].text)
            continue
        if start and out[start - 1].type == "CAR":
            start -= 1
        # "turn left and move forward repeatedly until …": the last, or both? After `then` the last
        # alone ("turn left, and then turn right 5 degrees repeatedly until …")
        sequenced = start and out[start - 1].type == "AND" and out[start - 1].text.lower() != "and"
        if not sequenced and any(t.type in ACTION_STARTS for t in out[:start]):
            out[k] = KeyTerm(REFUSED, _REPEATEDLY_WHICH_HELP, out[k].span, out[k].text)
            continue
        keep = KeyTerm("KEEP", "keep", out[k].span, out[k].text)
        out[start:k + 1] = [keep, *out[start:k]]
    return out


_READS = frozenset({"reads", "read", "measures"})
_COMPARISONS = frozenset({"GREATER", "LESS", "EQUAL", "ATLEAST", "ATMOST", "NOT", "NUMBER"})


def _comparison_verbs(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"if the front sensor reads less than 10 inches" is "… is less than 10 inches": a measuring
    verb between a reading and its comparison is the comparison's `is`, not a new measurement. And
    "does not exceed 30 inches" is "is not greater than 30 inches" (`exceeds` is `is greater than`
    in one word, so its `is` comes after the negation)."""
    out = list(terms)
    for k in range(1, len(out) - 1):
        if out[k].type == "GET" and out[k].text.lower() in _READS and out[k - 1].type == "VAR" and \
                out[k + 1].type in _COMPARISONS:
            out[k] = KeyTerm("IS", "is", out[k].span, out[k].text)
        elif out[k - 1].type == "NOT" and out[k].type == "IS" and out[k + 1].span == out[k].span:
            out[k - 1], out[k] = out[k], out[k - 1]
    return out


def _turning_is_possible(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"if turning left is possible, turn left" is "if the car can turn left, turn left": the turn
    a gapped `can` ("possible", "there is room") tests, written before it as its subject."""
    out = list(terms)
    for k in range(len(out) - 3):
        kinds = [t.type for t in out[k:k + 5]]
        at = 4 if kinds[3:4] == ["IS"] else 3
        if kinds[:2] == ["IF", "TURN"] and kinds[2] in _SIDES and kinds[at:at + 1] == ["CAN"] and \
                (k + at + 1 == len(out) or out[k + at + 1].type in ("COMMA", "OTHERWISE", "AND", *ACTION_STARTS)):
            out[k + 1:k + at + 1] = [out[k + at], out[k + 1], out[k + 2]]
    return out


_ORDER_STARTS = frozenset({"COMMA", "AND", "OTHERWISE"})


def _not_hit(terms: list[KeyTerm]) -> list[KeyTerm]:
    """An order not to hit something is `avoid` (thesis table 4.1): "make sure the car does not hit
    the wall", "never bump into obstacles", "…, do not crash into the wall". After a condition
    word it stays a test: "if the car does not hit the wall", "until the car hits the wall"."""
    out: list[KeyTerm] = []
    for term in terms:
        before = next((t.type for t in reversed(out[:-1]) if t.type != "CAR"), None)
        if term.type == "HIT" and out and out[-1].type == "NOT" and (before is None or before in _ORDER_STARTS) \
                and not _in_a_condition(out):
            negation = out.pop()
            out.append(KeyTerm("AVOID", "avoid", negation.span.to(term.span), f"{negation.text} {term.text}"))
        else:
            out.append(term)
    return out


_PROHIBITION_HELP = ("nlgraph runs what the rover is to do, not what it is not to do (never is a promise no "
                     "instruction keeps): say what it should do instead, e.g. `if the forward distance is at least 10 "
                     "inches, move forward 1 foot`, or `avoid the wall`")


def _prohibition(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Don't move forward", "never turn left", "…, and do not stop" forbid an action: refused with
    a help that says how to say what to do instead (it was "`Don't` does not fit here")."""
    out = list(terms)
    for k, term in enumerate(out[:-1]):
        starts = k == 0 or out[k - 1].type in ("COMMA", "AND")
        if term.type == "NOT" and starts and out[k + 1].type in ACTION_STARTS:
            out[k] = KeyTerm(REFUSED, _PROHIBITION_HELP, term.span, term.text)
    return out


_AVOID_WHILE_DRIVING_HELP = (
    "`avoid` is one action (look left and right, turn toward the side with more room, thesis table 4.1), so after a "
    "drive with no end it would run at once and turn the rover as soon as it starts; to drive until something is "
    "near and then avoid it, write e.g. `move forward until the forward distance is less than 20 inches, then avoid "
    "the wall`")
_BOUNDS = frozenset({"NUMBER", "COUNT", "UNTIL", "WHILE", "IF", "WHEN", "UNLESS", "OTHERWISE"})  # "otherwise": another path


def _avoid_after_a_drive(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"move forward and avoid the wall", "…, avoiding the wall", "… and never hit the wall" mean
    avoiding it while driving on, which no instruction does: `avoid` runs once. Right after a drive
    with no end in the same sentence it is refused; after a bounded one it follows it ("move
    forward 2 feet and avoid the wall")."""
    out: list[KeyTerm] = []
    for term in terms:
        if term.type == "AVOID":
            last = next((j for j in range(len(out) - 1, -1, -1) if out[j].type in ACTION_STARTS), None)
            if last is not None and out[last].type in ("MOVE", "VEER") and not any(t.type in _BOUNDS for t in out[last:]):
                term = KeyTerm(REFUSED, _AVOID_WHILE_DRIVING_HELP, term.span, term.text)
        out.append(term)
    return out


def _in_a_condition(terms: list[KeyTerm]) -> bool:
    """Whether the next term continues a condition ("while the camera does not see the ball and the car
    does not hit the wall"): a condition word comes after the last comma."""
    for term in reversed(terms):
        if term.type in ("COMMA", "OTHERWISE"):
            return False
        if term.type in CONDITION_WORDS:
            return True
    return False


_SIDES = frozenset({"LEFT", "RIGHT"})
_ANGLE_AFTER = frozenset({"LEFT", "RIGHT", "AROUND", "TO", "NUMBER"})  # "turn 180 degrees to the left"


def _degree_turn(terms: list[KeyTerm]) -> list[KeyTerm]:
    """A turn named with its angle before it: "make a 90 degree turn to the left", "take a 45-degree
    left turn" are "turn left 90 degrees", and "make a left turn of 90 degrees" too; "turn 180
    degrees" with no side is a half turn, "turn around 180 degrees" (either way ends facing back)."""
    out = list(terms)
    k = 0
    while k + 2 < len(out):
        first, second, third = out[k], out[k + 1], out[k + 2]
        kinds = [t.type for t in out[k + 2:k + 5]]
        if first.type == "NUMBER" and second.type == "DEGREES" and ("TURN" in kinds[:2]):
            if kinds[:3] in (["TURN", "TO", "LEFT"], ["TURN", "TO", "RIGHT"]):
                moved, used = [out[k + 2], out[k + 4]], 3  # "a 90 degree turn to the left"
            elif kinds[:2] in (["TURN", "LEFT"], ["TURN", "RIGHT"]):
                moved, used = [out[k + 2], out[k + 3]], 2  # "a 90 degree turn left"
            elif kinds[:2] in (["LEFT", "TURN"], ["RIGHT", "TURN"]):
                moved, used = [out[k + 3], out[k + 2]], 2  # "a 90-degree left turn"
            else:
                moved, used = ([out[k + 2]], 1) if kinds[0] == "TURN" else ([], 0)  # "a 90 degree turn": which way?
            if moved:
                made = k > 0 and out[k - 1].type in ("SET", "GET") and out[k - 1].text.lower() in _TURN_VERBS
                start = k - 1 if made else k  # "make a 90 degree turn": the verb is the turn's
                out[start:k + 2 + used] = moved + [first, second]
                k = start
                continue
        if first.type == "TURN" and second.type == "NUMBER" and second.value == repr(180.0) and third.type == "DEGREES" \
                and (k + 3 == len(out) or out[k + 3].type not in _ANGLE_AFTER):
            out.insert(k + 1, KeyTerm("AROUND", "around", second.span, second.text))  # "turn 180 degrees"
        elif first.type == "TURN" and second.type in _SIDES and third.type == "FROM" and third.text.lower() == "of" \
                and out[k + 3:k + 4] and out[k + 3].type == "NUMBER":
            del out[k + 2]  # "make a left turn of 90 degrees"
        k += 1
    return out


_TURN_VERBS = frozenset({"make", "makes", "making", "take", "takes", "taking"})


def _counted_turns(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"make two left turns", "take 3 right turns" are "turn left twice", "turn right 3 times", and
    "make one left turn" is "turn left"; the verb may go unsaid at the start of a clause ("… and
    finally one right turn", "then two left turns"), where nothing else could want the number."""
    out = list(terms)
    for k in range(len(out) - 3, -1, -1):
        if k + 3 > len(out):  # a replacement after it took a term out
            continue
        number, first, second = out[k:k + 3]
        if number.type != "NUMBER" or not float(number.value).is_integer():
            continue
        made = k > 0 and out[k - 1].type in ("SET", "GET") and out[k - 1].text.lower() in _TURN_VERBS
        start = k - 1 if made else k
        if not made and start > 0 and out[start - 1].type not in ("AND", "COMMA"):
            continue
        count = float(number.value)
        if count >= 2 and first.type in _SIDES and second.type == "TURN" and second.text.lower() == "turns":
            out[start:k + 3] = [KeyTerm("TURN", "turn", out[start].span, out[start].text),
                                KeyTerm(first.type, first.value, first.span.to(second.span), f"{first.text} {second.text}"),
                                KeyTerm("COUNT", number.value, number.span, number.text)]
        elif count == 1 and first.type == "TURN" and second.type in _SIDES and first.text.lower().endswith(" turn"):
            out[start:k + 3] = [first, second]  # "one left turn": the lexicon's `left turn`, once
    return out


_A_TURN_TO_A_SIDE = ({"TURN", "LEFT"}, {"TURN", "RIGHT"})


def _turn_to_a_side(terms: list[KeyTerm]) -> list[KeyTerm]:
    """The TURN and side terms of a turn to a side at the start of `terms`, the car aside (read
    either way: "turn [the car] left", or backwards from before an `if`); [] if none is there."""
    first = [t for t in terms[:4] if t.type != "CAR"][:2]
    return sorted(first, key=lambda t: t.type != "TURN") if {t.type for t in first} in _A_TURN_TO_A_SIDE else []


def _if_you_can(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"turn left if you can" is "turn left if the car can turn left", and "if possible, turn left"
    "if the car can turn left, turn left": `if … can` with nothing after `can` tests the turn to a
    side written just before the `if` or just after the comma (the thesis's table 4.2); "turn left
    when you can", "… as soon as possible" wait for it ("when the car can turn left, turn left").
    Anywhere else a bare `can` stays as written, an error the parser locates."""
    out: list[KeyTerm] = []
    for k, term in enumerate(terms):
        out.append(term)
        gapped = term.type == "CAN" and k >= 1 and terms[k - 1].type in ("IF", "WHEN", "CAR") and \
            (k + 1 == len(terms) or terms[k + 1].type in ("COMMA", "OTHERWISE", "AND"))
        head = k - 1 if gapped and terms[k - 1].type in ("IF", "WHEN") else k - 2
        if not gapped or head < 0 or terms[head].type not in ("IF", "WHEN"):
            continue
        before = terms[head - 1::-1] if head else []
        before = before[1:] if before and before[0].type == "COMMA" else before  # "turn left, if you can"
        after = terms[k + 2:] if k + 1 < len(terms) and terms[k + 1].type == "COMMA" else []
        out += [KeyTerm(t.type, t.value, term.span, term.text) for t in _turn_to_a_side(before) or _turn_to_a_side(after)]
    return out


_DO_SO_HELP = ("`do so` stands for an action, and here no `can` condition just before it names one: write the "
               "action (`turn left`; to do it again, `turn left twice`); `do so` is read only right after the condition "
               "it repeats, as in `if the car can turn left, do so`")


def _do_so(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"If the car can turn left, do so" (`do it`, `do that`) is "…, turn left": the action the `can`
    condition right before it tested. Anywhere else `do so` is REFUSED: dropped, it would leave the
    condition with another action or none ("if you can turn left, do so and move forward")."""
    out: list[KeyTerm] = []
    for term in terms:
        if term.type != "DO_SO":
            out.append(term)
            continue
        action = _tested_action(out)
        out += [KeyTerm(t.type, t.value, term.span, term.text) for t in action] if action else \
            [KeyTerm(REFUSED, _DO_SO_HELP, term.span, term.text)]
    return out


def _tested_action(before: list[KeyTerm]) -> list[KeyTerm]:
    """The action of an `if|when [the car] can ACTION,` that `before` ends with, or []."""
    if not before or before[-1].type != "COMMA":
        return []
    head = next((j for j in range(len(before) - 2, -1, -1) if before[j].type in CONDITION_WORDS), None)
    if head is None or before[head].type not in ("IF", "WHEN"):
        return []
    tested = [t for t in before[head + 1:-1] if t.type != "CAR"]
    if len(tested) < 2 or tested[0].type != "CAN" or tested[1].type not in ACTION_STARTS or \
            any(t.type in ("NOT", "COMMA", "AND", "OR", "CAN") for t in tested[1:]):
        return []
    return tested[1:]


_STOP_WHEN_HELP = ("the motion before this `stop when` ends by itself (its length, angle or time), so the stop "
                   "would wait, the rover at rest, for the condition: say which you mean, e.g. `move forward until "
                   "the forward distance is less than 20 inches` (stop at the condition), or `move forward 2 feet. "
                   "wait until …` (both)")


def _says_stop_when(terms: list[KeyTerm], k: int) -> bool:
    """Whether the three terms from k say "stop when" right after a motion: `and stop when|once …`,
    `, stop when …`, or the participle `, stopping if|when …` (a guard on the motion: "move forward,
    stopping if the forward distance is less than 10 inches"). `…, then stop when C` keeps its order."""
    types = [t.type for t in terms[k:k + 3]]
    if types == ["AND", "STOP", "WHEN"]:
        return terms[k].text.lower() == "and"
    if types == ["COMMA", "STOP", "WHEN"]:
        return terms[k + 1].text.lower() in ("stop", "stopping")
    return types == ["COMMA", "STOP", "IF"] and terms[k + 1].text.lower() == "stopping"


_KEEP_A_DISTANCE_HELP = ("`{word}` a distance from a wall asks to keep that distance, which only a wall follow does "
                         "as the rover moves: `follow the left wall at 20 inches`; to stop there, `move forward and "
                         "stop 20 inches from the wall`")
_AT_REST = ("stay", "sit", "remain", "hold", "stand", "keep", "pause")  # the pause verbs: no halt on the way


def _stop_at_a_distance(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Move forward and stop 10 inches from the wall" ("… in front of the wall") is "… and stop
    when you are 10 inches from the wall": the distance says when to stop, not how far to go.
    "Stay 20 inches from the left wall" asks to keep a distance, no stop: refused."""
    out = list(terms)
    for k in range(len(out) - 4, -1, -1):
        types = [t.type for t in out[k:k + 6]]
        if types[:3] != ["STOP", "NUMBER", "INCHES"] or types[3] not in ("FROM", "FORWARD"):
            continue
        wall = 4 + (types[4:5] in (["LEFT"], ["RIGHT"], ["FORWARD"], ["BACKWARD"]))
        if types[wall:wall + 1] != ["OBSTACLE"]:
            continue
        if out[k].text.lower().startswith(_AT_REST):
            out[k] = KeyTerm(REFUSED, _KEEP_A_DISTANCE_HELP.format(word=out[k].text.lower()), out[k].span, out[k].text)
            continue
        if types[3] == "FORWARD":  # "10 inches in front of the wall": from the wall ahead
            out[k + 3] = KeyTerm("FROM", "from", out[k + 3].span, out[k + 3].text)
        out[k + 1:k + 1] = [KeyTerm("WHEN", "when", out[k].span, ""), KeyTerm("IS", "is", out[k].span, "")]
    return out


def _stop_when_after_a_motion(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"turn left and stop when the camera sees the ball" is "turn left until …": the stop when C
    says the turn goes on until C, not the default 90° and then a wait for C with the rover at rest
    (which waits for ever when C did not come true in those 90°); so is `move forward, stopping if
    C`, not a drive and one test. After a motion with an amount of its own ("move forward 2 feet and
    stop when C", "turn left 30 degrees and …") the stop would only wait: REFUSED. So is a follow
    ("follow the left wall and stop when you see the ball": until C)."""
    out = list(terms)
    for k in range(len(out) - 3, 0, -1):
        if not _says_stop_when(out, k):
            continue
        verb = next((j for j in range(k - 1, -1, -1) if out[j].type in ACTION_STARTS), None)
        if verb is None or out[verb].type not in ("MOVE", "TURN", "VEER", "FOLLOW") or (verb and out[verb - 1].type == "KEEP"):
            continue
        between = [t.type for t in out[verb + 1:k]]
        # (a follow's number may be the distance it holds, not its end)
        ends = {"FOR", "SECONDS"} if out[verb].type == "FOLLOW" else {"NUMBER", "FOR", "AROUND"}
        if ends & set(between):
            start = k + 1 if out[k].type == "COMMA" else k  # the comma stays a comma
            out[start:k + 3] = [KeyTerm(REFUSED, _STOP_WHEN_HELP, out[start].span.to(out[k + 2].span),
                                        " ".join(t.text for t in out[start:k + 3] if t.text))]
        elif out[verb].type == "TURN" and set(between) <= {"LEFT", "RIGHT", "PACE", "CAR"} and \
                {"LEFT", "RIGHT"} & set(between) or out[verb].type in ("MOVE", "VEER") and out[k].type == "COMMA" \
                or out[verb].type == "FOLLOW":  # (a wall follow alone ends at a wall ahead, and the stop would wait there)
            out[k:k + 3] = [KeyTerm("UNTIL", "until", out[k].span.to(out[k + 2].span),
                                    " ".join(t.text for t in out[k:k + 3]))]
    return out


def _assignment(terms: list[KeyTerm]) -> list[KeyTerm]:
    """`measurement value = left distance` (`:=` too), as a program writes it, is `set the
    measurement value to the left distance`: an `=` right after the quantity a sentence starts with
    compares nothing, as a comparison needs `if`, `while` or `until` before it. (`==` stays a
    comparison, so such a sentence is an error; setting a measured quantity is E205.) So is `let the
    measurement value be the left distance` (`let` is filler; `be` after the quantity tests nothing)."""
    sign = 2 if len(terms) > 3 and terms[1].type == "COMMA" and terms[1].text == ":" and \
        terms[1].span.end == terms[2].span.start else 1
    if len(terms) <= sign + 1 or terms[0].type != "VAR" or terms[sign + 1].type not in ("VAR", "NUMBER") or not (
            terms[sign].type == "EQUAL" and terms[sign].text == "=" or terms[sign].type == "IS" and terms[sign].text.lower() == "be"):
        return terms
    said = terms[1].span.to(terms[sign].span)
    return [KeyTerm("SET", "set", said, "="), terms[0], KeyTerm("TO", "to", said, "="), *terms[sign + 1:]]


def _make_it_the(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Make the left distance (that, it) the measurement value": `make A B` gives A the role B, so
    what is set is B, the one of the two that can be set ("make the measurement value the left
    distance" sets it as well)."""
    for k, term in enumerate(terms[:-2]):
        if term.type == "SET" and term.text.lower().startswith(("make", "made")) and terms[k + 1].type == \
                terms[k + 2].type == "VAR" and terms[k + 1].value not in SETTABLE and terms[k + 2].value in SETTABLE \
                and (k + 3 == len(terms) or terms[k + 3].type in _CLAUSE_BREAKS):
            return [*terms[:k + 1], terms[k + 2], KeyTerm("TO", "to", terms[k + 2].span, term.text), terms[k + 1],
                    *terms[k + 3:]]
    return terms


_SEARCH_MOTIONS = frozenset({"TURN", "MOVE", "VEER", "FOLLOW"})
_CLAUSE_BREAKS = frozenset({"COMMA", "AND"})
_BEFORE_A_VERB = frozenset({"KEEP", "CAR", "PACE"})


def _search_by(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"look for the ball by turning right 5 degrees [at a time], then stop" is "turn right 5
    degrees until the camera sees the ball, then stop": the motion, repeated until the sighting
    (refused unless one motion with no condition of its own follows, and no second motion joined
    to it that might be part of the search: then the term is REFUSED, its value the lexicon's help).
    Key terms read `at a time` there as before `until`."""
    out = list(terms)
    for k, term in enumerate(out):
        if term.type != "SEARCH_BY":
            continue
        end = next((j for j in range(k + 1, len(out)) if out[j].type in _CLAUSE_BREAKS), len(out))
        motion = out[k + 1:end]
        verb = next((t.type for t in motion if t.type not in _BEFORE_A_VERB), None)  # "by slowly turning …"
        joined = [t for t in out[end:] if t.type not in _CLAUSE_BREAKS | _BEFORE_A_VERB][:1]  # the next clause's verb
        if verb not in _SEARCH_MOTIONS or any(t.type in CONDITION_WORDS or t.type == REFUSED for t in motion) \
                or joined and joined[0].type in ACTION_STARTS and said_in_ing(joined[0]):
            out[k] = KeyTerm(REFUSED, term.value, term.span, term.text)
            continue
        said = term.span.to(out[end - 1].span)  # the whole search, so what the loop reports reads in order
        sighting = [KeyTerm(kind, value, said, term.text) for kind, value in (("UNTIL", "until"), ("SEE", "sees"),
                                                                             ("BALL", "ball"))]
        return out[:k] + motion + sighting + _search_by(out[end:])  # a second search after it is read alike
    return out


_MAZE_SIDE_HELP = ("`follow the maze` keeps the left hand on the wall (the left-hand rule); for the right hand say "
                   "`follow the maze using the right-hand rule`")


_HOW_A_MAZE_IS_FOLLOWED = ("using", "following", "with", "by", "according")  # "… the maze with the left-hand rule"
_HOW_SAID_FIRST = ("using", "with", "by", "according")  # ("keep following the left-hand rule": `following` is the verb)
_RULE_FIRST_HELP = ("`{said}` says how a maze is followed, and the action after it is no maze follow: to follow the "
                    "maze by that rule, write `follow the maze {said}`; else end the rule's sentence before the action")


def _says_how(term: KeyTerm, how: tuple[str, ...] = _HOW_A_MAZE_IS_FOLLOWED) -> bool:
    """Whether a FOLLOW term is a rule said as how to follow ("using the right-hand rule"), not a verb."""
    words = term.text.lower().split()
    return term.type == "FOLLOW" and bool(words) and words[0] in how


def _rule_said_first(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Using the right-hand rule, follow the maze …" is the maze step by that rule, as with the rule
    after it; before any other action ("using the left-hand rule, turn left") the rule would run a
    whole maze first: REFUSED."""
    out = list(terms)
    for k in range(len(out) - 2, -1, -1):
        if not _says_how(out[k], _HOW_SAID_FIRST) or out[k + 1].type != "MAZE":
            continue
        end = next((j for j in range(k + 1, len(out)) if out[j].text != out[k].text), len(out))  # the rule's terms
        after = end + 1 if end < len(out) and out[end].type == "COMMA" else end
        if [t.type for t in out[after:after + 2]] == ["FOLLOW", "MAZE"] and not _says_how(out[after]):
            del out[end:after + 2]
        elif after < len(out) and action_at(out, after):
            out[k] = KeyTerm(REFUSED, _RULE_FIRST_HELP.format(said=out[k].text.lower()), out[k].span, out[k].text)
    return out


def _maze_by_its_rule(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Follow the maze using the right-hand rule" (with a comma or without) is the rule alone: the
    `using` says how the maze is followed, not a second follow after the first (which would take the
    left-hand rule); so is the rule said first (`_rule_said_first`). A side said after `the maze` in
    other words ("follow the maze on the right") may say where the maze is, not the hand to keep on
    its wall: REFUSED."""
    out = _rule_said_first(terms)
    for k in range(len(out) - 2, 0, -1):
        if out[k].type != "MAZE" or out[k - 1].type != "FOLLOW":
            continue
        rule = k + 2 if out[k + 1].type == "COMMA" else k + 1
        if rule < len(out) and _says_how(out[rule]):
            del out[k - 1:rule]
            continue
        side = k + 2 if out[k + 1].type == "TO" else k + 1  # ("to the right": a closest match would drop the `to`)
        if side < len(out) and out[side].type in ("LEFT", "RIGHT") and out[side].text != out[k].text:
            out[side] = KeyTerm(REFUSED, _MAZE_SIDE_HELP, out[side].span, out[side].text)
    return out


def _if_so_after_its_test(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"Check whether you see the ball, and if so, stop" is "if you see the ball, stop": `if so`
    right after the test the sentence asks, with no action between, opens that test's branch. Anywhere
    else in a sentence it stays a word that does not fit (at a sentence's start it is the branch of
    the test asked just before: nlgraph/ir/blocks.py)."""
    for k, term in enumerate(terms):
        if term.type != "ALSO" or term.value != "if so" or k == 0:
            continue
        head = next((j for j in range(k - 1, -1, -1) if terms[j].type in CONDITION_WORDS), None)
        # (an action after a separator is the branch already: a `can` test's own verb is not)
        if head is None or any(terms[j - 1].type in ("COMMA", "AND") and action_at(terms, j) for j in range(head + 1, k)):
            continue
        test = terms[:k - 1] if terms[k - 1].type == "AND" else terms[:k]  # "…, and if so, stop"
        after = k + 2 if terms[k + 1:k + 2] and terms[k + 1].type == "COMMA" else k + 1
        comma = [] if test[-1].type == "COMMA" else [KeyTerm("COMMA", ",", term.span, term.text)]
        return test + comma + _if_so_after_its_test(terms[after:])
    return terms


# each reading and the terms it starts from, in the order they apply
_READINGS = ((compound_amounts, {"NUMBER"}), (_counted_turns, {"NUMBER"}), (_search_by, {"SEARCH_BY"}),
             (_maze_by_its_rule, {"MAZE"}), (_if_not, {"IF", "UNLESS"}),
             (_if_so_after_its_test, {"ALSO"}), (_repeat_until, {"REPEAT", "KEEP"}), (_condition_then_repeat, {"REPEAT"}),
             (_do_the_following, {"REPEAT"}), (_wait_for_to, {"WAIT"}),
             (_count_first, {"COUNT"}), (_count_after_a_comma, {"COUNT"}), (between, {"BETWEEN"}),
             (walls_within, {"EXISTS"}), (walls_on_two_sides, {"EXISTS"}), (distances_of_two_sides, {"VAR", REFUSED}),
             (_repeatedly, {"REPEATEDLY"}), (_comparison_verbs, {"GET", "NOT"}), (_turning_is_possible, {"CAN"}),
             (_not_hit, {"HIT"}), (_prohibition, {"NOT"}), (_avoid_after_a_drive, {"AVOID"}),
             (_degree_turn, {"DEGREES"}), (_if_you_can, {"CAN"}), (_do_so, {"DO_SO"}),
             (_stop_at_a_distance, {"STOP"}), (_stop_when_after_a_motion, {"STOP"}), (or_more, {"OR"}),
             (but_stop_if, {REFUSED}),
             (condition_or_time, {"OR", "ELAPSED"}), (amount_or_condition, {"OR"}), (whichever_first, {"FIRST_OF"}),
             (shared_unit, {"AND", "OR"}),
             (_assignment, {"EQUAL", "IS"}), (_make_it_the, {"SET"}))

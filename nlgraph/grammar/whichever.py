"""Key terms → key terms: an action bounded by a time and a condition, whichever comes first
("move forward for 5 seconds or until C", "… until C or 5 seconds pass", "drive forward for 10
seconds, but stop if C"), the readings of nlgraph/grammar/rewrite.py that join a time to a
condition, or refuse what would be read as either half alone."""

from __future__ import annotations

from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, REFUSED, KeyTerm

# "2 feet or until C": a drive's length has no live value a wait can test with the condition
_WHICHEVER_LENGTH_HELP = ("`{amount} or {word} …` asks to stop at whichever comes first, and nlgraph can wait on a "
                          "time and a condition together, not on a length or an angle and a condition: give a time "
                          "(`for 5 seconds or {word} …`), or keep one of them, the amount (`{amount}`) or the "
                          "condition (`{word} the forward distance is less than 20 inches`)")
_WHICHEVER_FIRST_HELP = ("`{amount} or {word} …` needs the action it bounds written first: `move forward {amount} "
                         "or {word} the forward distance is less than 20 inches`")
_WHICHEVER_IF_HELP = ("`{amount} or {word} …` does not say when to stop: to stop at whichever comes first, the time or "
                      "the condition, write `or until …`")


def _opens_clause(term: KeyTerm) -> bool:
    """Whether what follows `term` starts afresh, with no action of its own before it (a time
    there bounds nothing: "when 5 seconds or until C", ", for 5 seconds or until C")."""
    return term.type in ("COMMA", "AND", "ALSO", "OTHERWISE") or term.type in CONDITION_WORDS


def amount_or_condition(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"move forward for 5 seconds or until C" (`wait 5 seconds or until C`): the `or` becomes
    WHICHEVER, whose head stops the action at whichever comes first. With a length or an angle
    (`2 feet or until C`), before no action, or with `if`/`when` after it, the `or` is REFUSED:
    read as either half alone it would be a different program."""
    out = list(terms)
    commas: list[int] = []  # "for 5 seconds, or until C": the comma goes with the `or`
    for k in range(1, len(out) - 1):
        unit = k - 2 if k >= 2 and out[k - 1].type == "COMMA" else k - 1
        if out[k].type == "OR" and out[unit].type in ("SECONDS", "INCHES", "DEGREES") \
                and out[k + 1].type in ("UNTIL", "WHILE", "WHEN", "IF"):
            start = unit - 1 if unit >= 1 and out[unit - 1].type == "NUMBER" else unit  # [for] NUMBER UNIT
            if start > 0 and out[start - 1].type == "FOR":
                start -= 1
            amount = " ".join(t.text for t in out[start:unit + 1]).lower()
            word = out[k + 1].text.lower()
            after_action = start > 0 and not _opens_clause(out[start - 1])
            if out[k + 1].type in ("WHEN", "IF"):
                help = _WHICHEVER_IF_HELP
            elif out[unit].type != "SECONDS":
                help = _WHICHEVER_LENGTH_HELP
            elif not after_action:
                help = _WHICHEVER_FIRST_HELP
            else:
                out[k] = KeyTerm("WHICHEVER", "or", out[k].span, out[k].text)
                commas += range(unit + 1, k)
                continue
            out[k] = KeyTerm(REFUSED, help.format(amount=amount, word=word), out[k].span, out[k].text)
    return [term for k, term in enumerate(out) if k not in commas]


_STOP_IF = ("but stop", "stopping")
# what `A until C` stops at C (a bare turn is 90°: cut short, or turning until C? a follow's loop ends, and stops nothing)
_OPEN_ENDED = frozenset({"MOVE", "VEER"})


def but_stop_if(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"drive forward for 10 seconds, but stop if you see the ball" (`stopping when`, …) is "drive
    forward for 10 seconds or until you see the ball": the stop ends the timed motion early; after a
    drive with no end ("move forward, but stop when …") it is the drive's end, `until`. After anything
    else (a length, an angle, a turn, a wait, which would end and not stop the rover) it is an error."""
    out = list(terms)
    for k, term in enumerate(out):
        if term.type != REFUSED or not term.text.lower().startswith(_STOP_IF):
            continue
        before = k - 1 if k >= 1 and out[k - 1].type == "COMMA" else k
        opening = max((j for j in range(before) if out[j].type in ACTION_STARTS | CONDITION_WORDS | {"COMMA", "AND"}),
                      default=None)
        start = opening if opening is not None and out[opening].type in ACTION_STARTS else None
        clause = [t.type for t in out[start:before]] if start is not None else []
        if clause[-3:] == ["FOR", "NUMBER", "SECONDS"] and clause[0] not in ("WAIT", "STOP"):
            out[k:k + 1] = [KeyTerm("OR", "or", term.span, term.text), KeyTerm("UNTIL", "until", term.span, term.text)]
        elif clause and clause[0] in _OPEN_ENDED and not {"NUMBER", "FOR"} & set(clause):
            out[before:k + 1] = [KeyTerm("UNTIL", "until", term.span, term.text)]
        else:
            out[k] = KeyTerm(REFUSED, term.value.replace("{said}", term.text.lower()), term.span, term.text)
        return out
    return out


def condition_or_time(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"move forward until C or for 5 seconds" (`or after 5 seconds`, `or 5 seconds`, and "until 5
    seconds pass or C") is "move forward 5 seconds or until C": the time is moved before the
    `until`, and the `or` with it, taking the `until`'s place so the head still starts there (the
    WHICHEVER that `amount_or_condition` makes of a time before `or until`)."""
    out = list(terms)
    for k, term in enumerate(out):
        if term.type not in ("UNTIL", "WHILE") or k == 0 or _opens_clause(out[k - 1]):
            continue  # a head that opens a clause bounds no action before it
        if term.type == "UNTIL" and [t.type for t in out[k + 1:k + 5]] == ["NUMBER", "SECONDS", "ELAPSED", "OR"] \
                and k + 5 < len(out):  # "until 5 seconds pass or C", the time first
            whichever = KeyTerm("WHICHEVER", "or", term.span, out[k + 4].text)
            return _refuse_elapsed(out[:k] + out[k + 1:k + 3] + [whichever, term] + out[k + 5:])
        for j in range(k + 2, len(out) - 2):
            if out[j].type in CONDITION_WORDS | {"COMMA", "OTHERWISE"}:
                break
            if out[j].type != "OR":
                continue
            said = out[j + 1]
            number = j + 2 if said.type == "FOR" or (said.type == "WHEN" and said.text.lower() == "after") else j + 1
            after = number + 2
            if after > len(out) or out[number].type != "NUMBER" or out[number + 1].type != "SECONDS":
                continue
            if number == j + 1 and after < len(out) and out[after].type == "ELAPSED":  # "or 5 seconds pass"
                after += 1
            if after == len(out) or out[after].type in ("COMMA", "AND", "FIRST_OF"):
                whichever = KeyTerm("WHICHEVER", "or", term.span, out[j].text)
                return _refuse_elapsed(out[:k] + out[number:number + 2] + [whichever] + out[k:j] + out[after:])
    return _refuse_elapsed(out)


_ELAPSED_HELP = ("`{said}` is read only in `… until C or N seconds {said}` (stop at whichever comes first); for a "
                 "time alone, write it with the action: `move forward for 5 seconds`, `wait 5 seconds`")


def _refuse_elapsed(terms: list[KeyTerm]) -> list[KeyTerm]:
    return [KeyTerm(REFUSED, _ELAPSED_HELP.format(said=t.text.lower()), t.span, t.text) if t.type == "ELAPSED" else t
            for t in terms]


_FIRST_OF_HELP = ("`{said}` restates how `… for 5 seconds or until C` ends, and belongs right after it (`move forward "
                  "for 5 seconds or until the camera sees the ball, {said}`); here no such `or until` comes before it")


def whichever_first(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"…, whichever comes first" right after `A for N seconds or until C` says again what the
    WHICHEVER `or` already says, so it is dropped (with the comma before it); anywhere else it is
    REFUSED rather than skipped, since it would refer to nothing."""
    out: list[KeyTerm] = []
    for term in terms:
        if term.type != "FIRST_OF":
            out.append(term)
            continue
        comma = 1 if out and out[-1].type == "COMMA" else 0
        condition = out[:len(out) - comma]
        opened = next((k for k in range(len(condition) - 1, -1, -1) if condition[k].type in ("WHICHEVER", "COMMA")), None)
        if opened is not None and condition[opened].type == "WHICHEVER":
            del out[len(out) - comma:]
        else:
            out.append(KeyTerm(REFUSED, _FIRST_OF_HELP.format(said=term.text.lower()), term.span, term.text))
    return out

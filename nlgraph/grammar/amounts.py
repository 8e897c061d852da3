"""Key terms → key terms: the readings of amounts (thesis §4.2.1's numbers and units), as
nlgraph/grammar/rewrite.py applies them: an amount in two units is their sum, `between` is two
comparisons, a unit said once belongs to both amounts of one comparison, `30 inches or more` is at
least 30 inches. None drops a term that carries meaning; one that cannot be read safely is REFUSED.
"""

from __future__ import annotations

from itertools import pairwise

from nlgraph.grammar.terms import REFUSED, KeyTerm

_AMOUNT_ENDS = frozenset({"NUMBER", "SECONDS", "INCHES", "DEGREES", "PERCENT"})
_RELATIONS = frozenset({"GREATER", "LESS", "EQUAL", "ATLEAST", "ATMOST", "THAN"})


def or_more(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"30 inches or more" is at least 30 inches, "2 seconds or less" at most 2 seconds: after an
    amount with no comparison word of its own, `or` + `more`/`less` (not `… than …`: "or more
    than the right distance" is a second comparison) is one term, ORMORE, read after the amount."""
    out: list[KeyTerm] = []
    k = 0
    while k < len(terms):
        term = terms[k]
        if term.type == "OR" and k + 1 < len(terms) and terms[k + 1].type in ("GREATER", "LESS") \
                and (k + 2 == len(terms) or terms[k + 2].type != "THAN") and out and out[-1].type in _AMOUNT_ENDS:
            number = next((j for j in range(len(out) - 1, -1, -1) if out[j].type == "NUMBER"), None)
            if number is not None and (number == 0 or out[number - 1].type not in _RELATIONS):
                more = terms[k + 1]
                value = "greater_equal" if more.type == "GREATER" else "less_equal"
                out.append(KeyTerm("ORMORE", value, term.span.to(more.span), f"{term.text} {more.text}"))
                k += 2
                continue
        out.append(term)
        k += 1
    return out


UNIT_TYPES = frozenset({"INCHES", "SECONDS", "DEGREES"})


def _scale(unit: KeyTerm) -> float:
    _, _, scale = unit.value.partition("*")
    return float(scale) if scale else 1.0


_BETWEEN_HELP = ("`between` needs two amounts joined by `and`, e.g. `if the forward distance is between 10 and 20 "
                 "inches` (or write both comparisons: `is at least 10 and at most 20 inches`)")


def _amount(terms: list[KeyTerm], k: int) -> list[KeyTerm]:
    """The number at `k` and its unit, if one follows: [] when no number is there."""
    if k >= len(terms) or terms[k].type != "NUMBER":
        return []
    return terms[k:k + 2] if k + 1 < len(terms) and terms[k + 1].type in UNIT_TYPES else terms[k:k + 1]


def _size(amount: list[KeyTerm]) -> float:
    return float(amount[0].value) * (_scale(amount[1]) if len(amount) == 2 else 1.0)


def between(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"is between 10 and 20 inches" is "is at least 10 and at most 20 inches" (the ends count; which
    way they go never shows on a rover whose sonar reads to a fraction of an inch); "is not between 10
    and 20 inches" is "is less than 10 or more than 20 inches". The smaller amount comes first
    whichever way round they are written; an amount without a unit takes the other's."""
    out: list[KeyTerm] = []
    k = 0
    while k < len(terms):
        term = terms[k]
        if term.type != "BETWEEN":
            out.append(term)
            k += 1
            continue
        low = _amount(terms, k + 1)
        joined = k + 1 + len(low)
        high = _amount(terms, joined + 1) if low and joined < len(terms) and terms[joined].type == "AND" else []
        if not high:
            out.append(KeyTerm(REFUSED, _BETWEEN_HELP, term.span, term.text))
            k += 1
            continue
        units = [a[1] for a in (low, high) if len(a) == 2]
        if units:  # "between 10 and 20 inches": the 10 is inches too
            low, high = (a if len(a) == 2 else [a[0], units[0]] for a in (low, high))
        if _size(low) > _size(high):
            low, high = high, low
        negated = bool(out) and out[-1].type == "NOT"
        if negated:
            out.pop()
        first, second = (("LESS", "less"), ("GREATER", "greater")) if negated else \
            (("ATLEAST", "greater_equal"), ("ATMOST", "less_equal"))
        joiner = KeyTerm("OR", "or", terms[joined].span, terms[joined].text) if negated else terms[joined]
        out += [KeyTerm(*first, term.span, term.text), *low, joiner, KeyTerm(*second, term.span, term.text), *high]
        k = joined + 1 + len(high)
    return out


_COMPARING = _RELATIONS | {"NOT", "IS", "ORMORE"}  # what may stand between two amounts of one comparison


def shared_unit(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"more than 30 and less than 50 cm": two comparisons of one quantity, joined by `and` or
    `or`, the unit said once: the 30 is cm too, as in `between 30 and 50 cm` (and "less than 30
    cm or more than 50": the 50 is). Read alone, the 30 would be 30 inches: a condition nobody wrote."""
    out = list(terms)
    numbers = [k for k, t in enumerate(out) if t.type == "NUMBER"]
    for a, b in reversed(list(pairwise(numbers))):  # from the end: an insertion moves what follows
        first, second = _amount(out, a), _amount(out, b)
        gap = [t.type for t in out[a + len(first):b]]
        if len(first) == len(second) or sum(t in ("AND", "OR") for t in gap) != 1 \
                or not all(t in _COMPARING or t in ("AND", "OR") for t in gap):
            continue
        if len(first) == 2:
            out.insert(b + 1, first[1])
        else:
            out.insert(a + 1, second[1])
    return out


NOT_A_COMPOUND_HELP = ("two amounts of one kind side by side: an amount in two units goes from the larger unit "
                        "down, the second part not below zero and less than one of the first unit (`2 feet 6 inches`, "
                        "`1 minute 30 seconds`); if one restates the other (`2 feet (24 inches)`), write only one of them")


def compound_amounts(terms: list[KeyTerm]) -> list[KeyTerm]:
    """"2 feet 6 inches" is 30 inches and "1 minute and 30 seconds" 90 seconds: an amount in a unit,
    then (after an optional `and`) one in a smaller unit of the same kind, less than one of the first
    unit (and not less than none), is their sum, in the smaller unit. Any other two amounts of one kind side by side are
    REFUSED: "2 feet (24 inches)" restates (the brackets are not terms), "2 feet 24 inches" and
    "turn left 90 degrees and 30 degrees" may mean a sum or a mistake."""
    out: list[KeyTerm] = []
    k = 0
    while k < len(terms):
        # not "between 2 feet and 18 inches": two amounts
        gap = 1 if k + 2 < len(terms) and terms[k + 2].type == "AND" and not (k and terms[k - 1].type == "BETWEEN") \
            else 0
        first, unit, second = terms[k], terms[k + 1:k + 2], terms[k + 2 + gap:k + 4 + gap]
        if first.type == "NUMBER" and unit and unit[0].type in UNIT_TYPES and len(second) == 2 and \
                second[0].type == "NUMBER" and second[1].type == unit[0].type:
            if _scale(second[1]) >= _scale(unit[0]) or _size(second) >= _scale(unit[0]) or float(second[0].value) < 0:
                out += [first, unit[0], *terms[k + 2:k + 2 + gap],
                        KeyTerm(REFUSED, NOT_A_COMPOUND_HELP, second[0].span.to(second[1].span),
                                f"{second[0].text} {second[1].text}")]
                k += 4 + gap
                continue
            total = float(first.value) * _scale(unit[0]) / _scale(second[1]) + float(second[0].value)
            text = " ".join(t.text for t in terms[k:k + 3 + gap])
            out += [KeyTerm("NUMBER", repr(total), first.span.to(second[0].span), text), second[1]]
            k += 4 + gap
            continue
        out.append(first)
        k += 1
    return out

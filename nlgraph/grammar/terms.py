"""The key-term token: what the scanner (nlgraph/grammar/keyterms.py) makes of a sentence's words
and the rewrites (nlgraph/grammar/rewrite.py) and the parser read."""

from __future__ import annotations

from dataclasses import dataclass

from nlgraph.diagnostics import Span

UNKNOWN = "UNKNOWN"
REFUSED = "REFUSED"  # a lexicon word that is always an error, with the entry's value as help
ACTION_STARTS = frozenset({"MOVE", "TURN", "STOP", "PAN", "GET", "SET", "FOLLOW", "AVOID", "VEER", "WAIT", "KEEP",
                           "REPEAT", "PHRASE", "CENTER"})
CONDITION_WORDS = frozenset({"IF", "WHILE", "UNTIL", "WHEN", "UNLESS"})
HEADING_MOTIONS = frozenset({"MOVE", "TURN", "VEER", "FOLLOW", "AVOID"})  # what leaves the rover facing some way


@dataclass(frozen=True, slots=True)
class KeyTerm:
    type: str
    value: str
    span: Span
    text: str


# verbs whose own form ends in -ing ("move forward, swing left" is an order, not a participle)
_ENDING_IN_ING = frozenset({"swing", "bring", "sing", "ring", "sling", "fling", "spring", "string", "sting", "wring",
                            "cling"})


def in_ing(word: str) -> bool:
    """Whether a verb is written in -ing (`turning`, `moving`), not one whose own form ends so (`swing`)."""
    word = word.lower()
    return word.endswith("ing") and word not in _ENDING_IN_ING


def said_in_ing(term: KeyTerm) -> bool:
    """Whether the term's words start with a verb in -ing (`turning left`, `using the right-hand rule`)."""
    words = term.text.split()
    return bool(words) and in_ing(words[0])


def action_at(terms: list[KeyTerm], k: int) -> bool:
    """Whether an action starts at terms[k] ("turn left", "the car turns left")."""
    verb = k + 1 if terms[k:k + 1] and terms[k].type == "CAR" else k
    return verb < len(terms) and terms[verb].type in ACTION_STARTS

"""What a motion takes from the motion before it. `keep going` goes on the way the rover was
going, and `keep moving forward and turning left` keeps up both, which only a condition can end;
`turn the other way` turns to the other side of the turn before; `go back` after a turn around is
refused (reverse, or the way the rover came?).

A KEEP with a motion that names no direction reads it from the motion before it: `keep going`
(`keep moving`, `go on`) right after `back up` goes on backward, and `keep turning` right after
`turn right` turns on to the right (in its sentence, or as the last motion of the sentences before
it in the paragraph). Read alone, the drive would go forward, which nobody said, and the turn would
have no side. `keep going` right after a turn by less than 90° (a step: `turn right 5 degrees`) is
refused: keep turning in such steps, or drive on the new heading? After a corner's turn (`Turn
left. Keep going.`) it drives on, forward. A kept motion with no speed of its own goes on at the
speed of the one it keeps up (`move forward slowly. keep going`: slowly still; a speed holds for
its motion only)."""

from __future__ import annotations

from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, HEADING_MOTIONS, REFUSED, KeyTerm, said_in_ing

_DIRECTIONS = frozenset({"FORWARD", "BACKWARD", "LEFT", "RIGHT", "AROUND"})
_GOES_ON = {"MOVE": frozenset({"BACKWARD"}), "TURN": frozenset({"LEFT", "RIGHT"}),
            "VEER": frozenset({"LEFT", "RIGHT"})}  # what a kept motion with no direction takes from the one before

_GO = frozenset({"go", "goes", "going"})  # the verb of any doing, where `moving` and `driving` say a drive
_GOING_AFTER_A_TURN_HELP = ("`keep going` right after a turn by a step (less than 90°) may ask to keep turning or to drive on, and nlgraph does "
                            "not guess which: say `keep turning{side} …` or `keep moving forward …`")
# a motion's verb, the direction, the speed and (a turn) the angle it said (None: none)
Going = tuple[str, str | None, float | None, float | None]


def kept_going(terms: list[KeyTerm], going: Going | None) -> list[KeyTerm]:
    """`terms` with the direction said after each directionless kept motion that follows the same
    motion going a way it can go on (`going`: the paragraph's last motion before this sentence)."""
    out: list[KeyTerm] = []
    for k, term in enumerate(terms):
        out.append(term)
        if term.type == "OTHERWISE":
            going = None  # "If C, back up. Otherwise keep going.": where the rover did not back up
        if term.type not in HEADING_MOTIONS:
            continue
        said, pace = _direction(terms, k), _pace(terms, k)
        if said is None and going is not None and going[0] == "TURN" and going[3] is not None and going[3] < 90 \
                and term.type == "MOVE" and term.text.lower() in _GO and _kept(terms, k):
            side = (f" {going[1].lower()}" if going[1] in ("LEFT", "RIGHT") else "") + f" {going[3]:g} degrees at a time"
            out[-1] = KeyTerm(REFUSED, _GOING_AFTER_A_TURN_HELP.format(side=side), term.span, term.text)
            going = None
            continue
        if going is None or going[0] != term.type or said not in (None, going[1]) or not _kept(terms, k):
            going = term.type, said, pace, _angle(terms, k)
            continue
        way, went_at = going[1], going[2]
        if said is None and way is not None and way in _GOES_ON.get(term.type, ()):
            out.append(KeyTerm(way, way.lower(), term.span, term.text))
        if pace is None and went_at is not None:
            out.append(KeyTerm("PACE", f"{went_at:g}", term.span, term.text))
        going = term.type, way, went_at if pace is None else pace, _angle(terms, k)
    return out


_OPPOSITE = {"LEFT": "RIGHT", "RIGHT": "LEFT"}


def the_other_way(terms: list[KeyTerm], going: Going | None) -> list[KeyTerm]:
    """"Turn left. Then turn the other way.": a turn `the other way` right after a turn to one side
    turns to the other side (with its own amount, or the default, as `turn right` would). After
    anything else the phrase stays refused: the way it names is unknown."""
    out = list(terms)
    for k, term in enumerate(out):
        if term.type == REFUSED and term.text.lower().startswith(("the other", "the opposite")) and k and \
                out[k - 1].type == "TURN":
            last = next((j for j in range(k - 2, -1, -1) if out[j].type in HEADING_MOTIONS), None)
            before = motion_of(out, last) if last is not None else going
            side = _OPPOSITE.get(before[1] or "") if before is not None and before[0] == "TURN" else None
            if side is not None:
                out[k] = KeyTerm(side, side.lower(), term.span, term.text)
    return out


def ends_going(terms: list[KeyTerm], before: Going | None) -> Going | None:
    """The sentence's last motion, as `kept_going` takes it; with no motion in it, what came before."""
    last = next((k for k in range(len(terms) - 1, -1, -1) if terms[k].type in HEADING_MOTIONS), None)
    return before if last is None else motion_of(terms, last)


def motion_of(terms: list[KeyTerm], k: int) -> Going:
    """The motion at `k`, and the direction and speed its clause says."""
    return terms[k].type, _direction(terms, k), _pace(terms, k), _angle(terms, k)


def _angle(terms: list[KeyTerm], k: int) -> float | None:
    """The angle the turn at `k` says in its clause (`turn right 5 degrees`, `turn 5 degrees to the right`)."""
    if terms[k].type != "TURN":
        return None
    for j in range(k + 1, len(terms) - 1):
        term = terms[j]
        if term.type == "NUMBER" and terms[j + 1].type == "DEGREES":
            return float(term.value)
        if term.type in ("COMMA", "AND", "OR") or term.type in CONDITION_WORDS or term.type in ACTION_STARTS:
            return None
    return None


def _pace(terms: list[KeyTerm], k: int) -> float | None:
    """The speed said with the motion at `k`: `slowly` before it (`slowly move forward`, `the car
    slowly turns`) or in its clause (`move slowly forward`, `move forward at 30 percent`)."""
    before = k - 1 if k and terms[k - 1].type == "CAR" else k
    if before and terms[before - 1].type == "PACE":
        return float(terms[before - 1].value)
    for j in range(k + 1, len(terms)):
        term = terms[j]
        if term.type == "PACE":
            return float(term.value)
        if term.type == "USING" and [t.type for t in terms[j + 1:j + 3]] == ["NUMBER", "PERCENT"]:
            return float(terms[j + 1].value)
        if term.type in ("COMMA", "AND", "OR") or term.type in CONDITION_WORDS or term.type in ACTION_STARTS:
            return None
    return None


def _direction(terms: list[KeyTerm], k: int) -> str | None:
    """The direction the motion at `k` says in its clause: `turn left`, `turn the car left`, `turn
    to the right`, `turn 5 degrees to the left`, `go 2 feet backward`."""
    for term in terms[k + 1:]:
        if term.type == "CAMERA":
            return None  # "turn the camera left": a pan, which no kept turn of the car goes on with
        if term.type in _DIRECTIONS:
            return term.type
        if term.type in ("COMMA", "AND", "OR") or term.type in CONDITION_WORDS or term.type in ACTION_STARTS:
            return None
    return None


def _kept(terms: list[KeyTerm], k: int) -> bool:
    """The motion at `k` is kept up, said so before it: `keep going`, `the car should keep turning`
    (not the `keep` that `move 1 foot at a time` is read with, which says no more than `move`)."""
    before = k - 1 if k and terms[k - 1].type == "CAR" else k
    return before > 0 and terms[before - 1].type == "KEEP" and terms[before - 1].span.start < terms[k].span.start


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
        if term.type in ACTION_STARTS and term.type != "KEEP" and said_in_ing(term) \
                and terms[k - 1].type in ("AND", "COMMA"):
            out[k] = KeyTerm(REFUSED, _BOTH_KEPT_HELP, term.span, term.text)
    return out


_BACK_AFTER_AROUND_HELP = ("after a turn around, `go back` may mean reverse or drive back the way the rover came: say "
                           "which, `move backward 2 feet` or `move forward 2 feet`")


def back_after_turning_around(terms: list[KeyTerm], turned_around: bool) -> list[KeyTerm]:
    """`turn around and go back 2 feet` (`drive back`, or `Turn around. Go back.`) is refused: `go
    back` is a reverse elsewhere ("go back 1 foot"), but after a half turn the user likely means
    the way the rover came, which is forward."""
    out = list(terms)
    for k, term in enumerate(out):
        if term.type == "TURN":
            turned_around = _turns_around(out, k)
        elif term.type == "MOVE" and turned_around and out[k + 1:k + 2] and out[k + 1].type == "BACKWARD" \
                and out[k + 1].text.lower() == "back":  # not `back up` or `reverse`, which say which way
            out[k + 1] = KeyTerm(REFUSED, _BACK_AFTER_AROUND_HELP, out[k + 1].span, out[k + 1].text)
        elif term.type in HEADING_MOTIONS:
            turned_around = False
    return out


def ends_turned_around(terms: list[KeyTerm], before: bool) -> bool:
    """The sentence's last motion is a turn around (`turn around`, `do a u-turn`); with no motion
    in it (a wait, a stop) what the sentences before it left."""
    last = next((k for k in range(len(terms) - 1, -1, -1) if terms[k].type in HEADING_MOTIONS), None)
    return before if last is None else _turns_around(terms, last)


def _turns_around(terms: list[KeyTerm], k: int) -> bool:
    return terms[k].type == "TURN" and k + 1 < len(terms) and terms[k + 1].type == "AROUND"

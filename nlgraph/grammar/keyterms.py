"""Sentence → key-term tokens (thesis §4.2.1), longest phrase first.

A word that is neither a key term nor filler becomes an UNKNOWN term: the correction stage
(nlgraph/grammar/correct.py) either finds the one key term it was a misspelling of, or reports it.
No word is ever dropped here.
"""

from __future__ import annotations

from dataclasses import dataclass
from nlgraph.diagnostics import Source, Span
from nlgraph.grammar.lexicon import Lexicon
from nlgraph.grammar.numbers import FRACTIONS, NUMBER_WORDS, read_number
from nlgraph.grammar.going_on import (Going, back_after_turning_around, ends_going, ends_turned_around, kept_going,
                                     kept_together, the_other_way)
from nlgraph.grammar.amounts import NOT_A_COMPOUND_HELP, UNIT_TYPES
from nlgraph.grammar.rewrite import rewrite
from nlgraph.grammar.looked import (measured_where_looked, panned_to_a_side, side_looked_at, side_panned_last,
                                    walls_where_looked)
from nlgraph.grammar.order import at_the_same_time, in_the_order_they_happen
from nlgraph.grammar.sentences import Sentence
from nlgraph.grammar.terms import ACTION_STARTS, CONDITION_WORDS, REFUSED, UNKNOWN, KeyTerm
from nlgraph.grammar.words import words_of

# punctuation that carries no meaning (a comma or semicolon is a key term)
QUIET = frozenset({".", "!", "?", "'", '"', "(", ")", "-", "–", "—", "`", "“", "”", "„", "‘", "’", "«", "»", "…"})
# unit marks that only mean a unit right after a number: "12 in", 12", 5'
_AFTER_NUMBER = {"in": (("INCHES", "in"),), '"': (("INCHES", "in"),), "″": (("INCHES", "in"),),
                 "'": (("INCHES", "in*12"),), "′": (("INCHES", "in*12"),)}

def _amount_of_a_kind(words, i: int, unit: str, lexicon: Lexicon) -> bool:
    """A number at words[i] and a unit of the kind `unit` (INCHES, SECONDS, DEGREES) after it."""
    number = read_number(words, i) if i < len(words) else None
    return number is not None and number[1] < len(words) and _unit_of(words[number[1]][0], lexicon) == unit


def _unit_of(word: str, lexicon: Lexicon) -> str | None:
    """The kind of unit (INCHES, SECONDS, DEGREES, …) a one-word unit names, else None."""
    meaning = _AFTER_NUMBER.get(word) or lexicon.phrases.get((word,), ())
    return meaning[0][0] if meaning else None


def _closes_a_quote(text: str, at: int) -> bool:
    """Whether the mark at text[at] (`"` or `'`) ends a quotation opened on its line with the same
    mark (`"move forward 2"`, `"Turn left. Move forward 24."`): then it is no inch or foot mark, and
    the number before it has no unit. The marks that count are the quotes: those not right after a
    digit (`2' 6"` are units)."""
    if text[at] not in "\"'":  # ("in" is no mark: counting its `i`s, "turn left quickly. Move forward 18 in" lost its unit)
        return False
    line_start = text.rfind("\n", 0, at) + 1
    return sum(1 for k in range(line_start, at) if text[k] == text[at] and not text[k - 1:k].isdigit()) % 2 == 1


_ABOUT_A_NUMBER = ("before a number this reads as \"roughly\", which nlgraph does not guess; `turn around` alone is a "
                   "half turn (180°), and for an angle say which way and how far: `turn left 45 degrees`")
_ABOUT_AN_AMOUNT = ("before a number this reads as \"roughly\", which nlgraph does not guess: give the amount itself "
                    "(`move forward 2 feet`, `wait 3 seconds`)")


_TIME_AFTER_HELP = ("a time right before `after` may say how much later to act or how long the action lasts, and "
                    "nlgraph does not guess which: for later, say `after you see the ball, wait 3 seconds, then stop`; "
                    "for how long, `stop for 3 seconds after you see the ball`")
_BEHIND_A_MOTION = ("after a motion, `behind` may name a place behind something (nlgraph goes to no place by itself) "
                    "or the way back: to drive backward say `move backward` or `back up`; `behind` tells where a wall is "
                    "(`until the wall behind is 10 inches away`)")
_TURN_BACK_HELP = ("after a turn to the {side}, `turn back` may mean a half turn or turning back the way the rover "
                   "faced before: say which, `turn around` or `turn {other}` with the angle of the turn before "
                   "(`turn {other} 90 degrees`)")
_TURN_BACK_PANNED_HELP = ("after a pan, `turn back` may mean the camera back or the car around: say which, `pan the "
                          "camera to the center` or `turn around`")


def _roughly(words, j: int) -> bool:
    """A number of degrees (or none) after `around`/`about`: "turn about 45 degrees" means roughly
    45, not a half turn. A count ("turn around 3 times") and 180 itself are a half turn."""
    number = read_number(words, j) if j < len(words) else None
    if number is None:
        return False
    value, after = number
    return value != 180 and (after >= len(words) or words[after][0] not in ("times", "time"))


_STEPS = frozenset({"steps", "increments"})


def _steps_at_a_time(words: list) -> list:
    """"in 5-degree steps", "in steps of 5 degrees", "in 5 degree increments" are "5 degrees at a
    time" (each word keeps its place in the text, for the spans)."""
    out = list(words)
    for k in range(len(out) - 3):
        if out[k][0] != "in":
            continue
        rest = [w for w, _, _ in out[k + 1:k + 6]]
        if rest[:1] in (["steps"], ["increments"]) and rest[1:2] == ["of"] and len(rest) >= 4:
            number, unit, end = out[k + 3], out[k + 4], k + 5  # "in steps of 5 degrees"
            steps = out[k + 1]
        else:
            dash = 1 if rest[1:2] == ["-"] else 0  # "5-degree": the tokenizer splits the dash off
            if len(rest) < 3 + dash or rest[2 + dash] not in _STEPS:
                continue
            number, unit, steps, end = out[k + 1], out[k + 2 + dash], out[k + 3 + dash], k + 4 + dash
        at, a, time = ("at", *out[k][1:]), ("a", *steps[1:]), ("time", *steps[1:])
        return out[:k] + [number, unit, at, a, time] + out[end:]
    return out


_UNTIL_OR_WHILE = frozenset({"until", "till", "til", "while", "whilst"})  # and `as long as`: _says_until_when


def _says_until_when(words, j: int) -> bool:
    """Whether the words from j say how long a step goes on: `until`, `whilst`, `as long as`, …"""
    return j < len(words) and (words[j][0] in _UNTIL_OR_WHILE or
                               [w for w, _, _ in words[j:j + 3]] in (["as", "long", "as"], ["so", "long", "as"]))


_AT_A_TIME_HELP = ("`at a time` asks for the step again and again: say until when, e.g. `turn right 5 degrees at a time "
                   "until the camera sees the orange ball`, or how many times, e.g. `turn right 5 degrees 3 times`")
_ONCE_ENDS = frozenset({",", ";", "and", "then"})  # after these `once` is a count; before a condition, `when`


# a pronoun and its verb in one word: apart, `it` can name what was measured ("If it's more than 30
# inches") and `are` is a copula as when written out
_CONTRACTIONS = {"it's": ("it", "is"), "that's": ("that", "is"), "you're": ("you", "are"), "we're": ("we", "are")}


# other ways to open the first step, read as `First,` (after sentences that said actions, E208 as it is)
_FIRST_PHRASES = (("first", "of", "all"), ("first", "off"), ("to", "begin", "with"), ("to", "start", "with"),
                  ("to", "begin"), ("to", "start"), ("before", "you", "start"), ("before", "you", "begin"),
                  ("before", "starting"), ("before", "beginning"), ("before", "anything", "else"))


def _first_said_otherwise(words: list) -> list:
    """`words` with a sentence's opening `First of all,` `To begin with,` `Before you start,` … as `first,`."""
    for phrase in _FIRST_PHRASES:
        n = len(phrase)
        if tuple(w for w, _, _ in words[:n]) == phrase and words[n:n + 1] and words[n][0] == ",":
            return [("first", words[0][1], words[n - 1][2]), *words[n:]]
    return words


def _uncontracted(words: list) -> list:
    out = []
    for word, start, end in words:
        if word in _CONTRACTIONS:
            first, second = _CONTRACTIONS[word]
            out += [(first, start, start + len(first)), (second, start + len(first), end)]
        else:
            out.append((word, start, end))
    return out


_INSIDE_AN_AMOUNT = frozenset({"NUMBER", "FOR", "TO", "FROM", "THAN"})
# ways to say `again`: "turn left once more", "move forward 2 feet one more time"
_AGAIN_PHRASES = (("again",), ("once", "more"), ("one", "more", "time"))
_AGAIN_STARTS = frozenset(phrase[0] for phrase in _AGAIN_PHRASES)


def _again_phrase(words, i: int) -> int:
    """How many words from words[i] say `again` (0 when they do not)."""
    for phrase in _AGAIN_PHRASES:
        if tuple(w for w, _, _ in words[i:i + len(phrase)]) == phrase:
            return len(phrase)
    return 0


def _again_adds_nothing(terms: list[KeyTerm], words, i: int) -> bool:
    """`again` right after an action says only that it happened before ("then turn left again").
    After a comma or `and` ("…, and again", "do that again") or as "again and again" it asks for
    a repetition nlgraph would have to guess: then it is an unknown word, an error."""
    if not terms or terms[-1].type in ("COMMA", "AND") or terms[-1].type in _INSIDE_AN_AMOUNT:
        return False  # (inside an amount, "for 2 again seconds", it is a word that does not fit)
    following = [w for w, _, _ in words[i + 1:i + 3]]
    return following != ["and", "again"]


_AGAIN_IN_A_CONDITION_HELP = ("`again` in a condition may ask for it to stop holding and then hold again (the ball lost, "
                              "then seen again), and nlgraph tests only what holds now: leave `again` out, or say the "
                              "steps: `until the camera does not see the ball, turn left`, then `until the camera sees "
                              "the ball, turn left`")


def _in_a_condition(terms: list[KeyTerm]) -> bool:
    """The terms end inside a condition: its word (`if`, `until`, …) comes after the last action."""
    acted = max((k for k, t in enumerate(terms) if t.type in ACTION_STARTS), default=-1)
    return acted < max((k for k, t in enumerate(terms) if t.type in CONDITION_WORDS), default=-1)


_AMOUNT_AFTER = frozenset({"for", "up", "at", "by", "to"})  # ("up until"; and what _says_until_when reads)
_MOTIONS = frozenset({"MOVE", "TURN"})
_AMOUNTS = frozenset({"NUMBER", "AROUND", "UNTIL", "WHILE", "FOR", "KEEP"})
_CLAUSE_END_TERMS = frozenset({"COMMA", "AND"})  # (the words that end one: _CLAUSE_ENDS)


def _motion_key(terms: list[KeyTerm], verb: int) -> str:
    direction = next((t.type for t in terms[verb + 1:verb + 4] if t.type in ("LEFT", "RIGHT", "FORWARD", "BACKWARD")), "")
    return f"{terms[verb].type} {direction}"


def _bare_motions(terms: list[KeyTerm], bare: frozenset[str]) -> frozenset[str]:
    """The motions (`turn left`, `move forward`) whose last mention, here or before, said no
    amount of its own: `turn left again` repeats such a one exactly."""
    found = set(bare)
    for verb, term in enumerate(terms):
        if term.type in _MOTIONS:
            clause = []
            for later in terms[verb + 1:]:
                if later.type in _CLAUSE_END_TERMS or later.type in _MOTIONS:
                    break
                clause.append(later.type)
            (found.discard if _AMOUNTS & set(clause) else found.add)(_motion_key(terms, verb))
    return frozenset(found)


@dataclass(frozen=True, slots=True)
class Before:
    """What the sentences before one in its paragraph said that a word in it may refer to: the
    variable measured last (`it`), the motions last said without an amount (`again`) and the side
    it ended by panning to (`the distance`), whether the ball was named (`see it`) and whether it
    ended with a turn around (`go back`)."""
    measured: str | None = None
    bare_motions: frozenset[str] = frozenset()
    panned: str | None = None  # the side the sentence before ended by panning to
    ball: bool = False
    turned_around: bool = False  # its last action was a turn around (`go back` after it: which way?)
    going: Going | None = None  # its last motion and its direction (`keep going` after `back up` goes on backward)
    acted: bool = False  # an action was said since the paragraph or the last block (`Repeat 3 times:`) opened

    def after(self, terms: list[KeyTerm], opens_block: bool = False) -> Before:
        """What a sentence with these terms leaves for the next; `opens_block`: the lines indented
        under it are its body (`Sentence.opens_block`)."""
        conditional = any(t.type in CONDITION_WORDS or t.type in ("OTHERWISE", "REPEAT") for t in terms)
        return Before(_named_last(terms) or self.measured, _bare_motions(terms, self.bare_motions),
                      None if conditional else side_panned_last(terms),
                      self.ball or any(t.type == "BALL" for t in terms), ends_turned_around(terms, self.turned_around),
                      ends_going(terms, self.going),
                      not opens_block and (self.acted or any(t.type in ACTION_STARTS for t in terms)))


def _named_last(terms: list[KeyTerm]) -> str | None:
    """What a sentence named last that `If it is …` in the next may mean: what it measured last, or
    the one quantity its last condition tests when that comes after ("If the forward distance is
    less than 10 inches, turn left. If it is more than 30 inches, turn right.")."""
    get = next((k for k in range(len(terms) - 2, -1, -1) if terms[k].type == "GET" and terms[k + 1].type == "VAR"), -1)
    condition = _last_condition(terms)
    if condition is not None and condition > get:
        clause = [t for t in terms[condition:] if t.type != "COMMA"]
        end = next((k for k, t in enumerate(clause) if t.type in ACTION_STARTS), len(clause))
        named = {t.value for t in clause[:end] if t.type == "VAR"}
        if len(named) == 1:
            return named.pop()
    return terms[get + 1].value if get >= 0 else None


def _last_condition(terms: list[KeyTerm]) -> int | None:
    """Where the last condition word (`if`, `while`, …) of these terms stands."""
    return next((k for k in range(len(terms) - 1, -1, -1) if terms[k].type in CONDITION_WORDS), None)


NOTHING_BEFORE = Before()  # a paragraph's first sentence (frozen, so one is enough)


def _again_without_amount(terms: list[KeyTerm], words, i: int, bare_before: frozenset[str],
                          written: str) -> str | None:
    """`move forward again` or `turn left again` with no amount of its own asks for the motion
    as it was the time before (`Move forward 10 inches. Turn left. Move forward again.`), which
    nlgraph does not look back for: a bare motion would drive on with no end or turn the default
    90°, a different program. It is read when the motion said before had no amount either
    ("turn left. move forward 1 foot, then turn left again"), or this one says its own."""
    verb = next((j for j in range(len(terms) - 1, -1, -1) if terms[j].type in ACTION_STARTS), None)
    if verb is None or terms[verb].type not in _MOTIONS or _AMOUNTS & {t.type for t in terms[verb:]} \
            or any(t.type == "KEEP" for t in terms):  # "keep moving forward again": no end, as said
        return None
    if i + 1 < len(words) and (words[i + 1][0] in _AMOUNT_AFTER or _says_until_when(words, i + 1)
                               or read_number(words, i + 1) is not None):
        return None
    if _motion_key(terms, verb) in _bare_motions(terms[:verb], bare_before):
        return None
    said = " ".join(t.text for t in terms[verb:]).lower()
    amount = "what angle, e.g. `{} 45 degrees again`" if terms[verb].type == "TURN" else \
        "how far or how long, e.g. `{} 10 inches again` or `{} for 2 seconds again`"
    return (f"`{written}` after `{said}` asks for it as it was the time before, and nlgraph does not look back "
            f"for it: say {amount.format(said, said)}")


# After one of these a filler word is a noun the sentence is about ("go back to the start", "take
# the first left"), so it is not skipped: dropping it would leave a different sentence.
_DETERMINERS = frozenset({"the", "a", "an", "its", "your", "this", "these", "those"})
# `either … or`, `both … and` only stress a pair the sentence writes out; before a bare noun
# ("if either distance is …", "get both distances") they ask for readings nlgraph would guess.
_PAIRED = {"either": "or", "both": "and"}
_CLAUSE_OPENINGS = frozenset({"the", "you", "there", "it", "we"})  # "until either you see the ball or …"
_PAIRED_HELP = ("`{word}` before a word for a sensor asks for more than one reading: write each condition out, "
                "e.g. `if the left distance is less than 10 inches {pair} the right distance is less than 10 inches`")
_DIRECTION_TYPES = frozenset({"FORWARD", "BACKWARD", "LEFT", "RIGHT", "AROUND"})  # where a motion goes
_MOTION_WORDS = _DIRECTION_TYPES | {"MOVE", "TURN", "VEER"}
_PLACE_HELP = ("after a motion, `{word}` names a place nlgraph cannot find: say how far or until when, e.g. "
               "`move forward 2 feet` or `move forward until the forward distance is less than 20 inches`")
_DIRECTIONS = frozenset({"LEFT", "RIGHT", "FORWARD", "BACKWARD", "UP", "DOWN", "CENTER"})
_DIRECTION_HELP = ("`direction` is filler only after the direction it names (`turn in the left direction`); here it "
                   "asks for a way nlgraph would guess: say it, e.g. `turn around` or `move backward`")
_BLOCK_HEADS = CONDITION_WORDS | {"REPEAT", "OTHERWISE"}
_DONE_IN_BLOCK_HELP = ("inside a conditional or a loop, `when that is done` could mean after the whole block or after "
                       "its last action: end the sentence before it, e.g. `while the left distance is less than 50 "
                       "inches, follow the left wall. When that is done, stop.`")
_SUBJECT_WORDS = frozenset({"the", "car", "rover", "robot", "vehicle", "camera", "you", "it", "we", "i"})
_CLAUSE_ENDS = frozenset({",", ";", ":", ".", "!", "and", "then", "if", "when", "unless", "before", "after", "once",
                          *_UNTIL_OR_WHILE})
_FIRST_HELP = ("`first` after an action asks to run it before what is written ahead of it; nlgraph runs actions "
               "in the order they are written: write that action first")
_FIRST_INSIDE_HELP = ("`first` inside a sentence may ask to run what follows it before what is written ahead of it; "
                      "nlgraph runs actions in the order they are written: write them in the order they run, and leave "
                      "`first` out (or begin the sentence with it: `First, pan the camera right, then turn left`)")
_FIRST_AFTER_HELP = ("`{word}` after sentences that said actions may ask to run this one before them; nlgraph runs "
                     "sentences in the order they are written: move this sentence before them, or leave out `{word}` "
                     "if it comes after them (`then`, `next`)")
_WHOLE_TURNS = frozenset({"turn", "turns", "revolution", "revolutions", "rotation", "rotations"})  # after half, quarter
_TURN_PARTS = frozenset({*FRACTIONS, "full"})  # "a quarter turn", "one full turn"
# after any number ("turn left 2 revolutions"); `turns` is not one: "… less than 40 it turns left" is the verb
_REVOLUTIONS = frozenset({"revolution", "revolutions", "rotation", "rotations"})
_RANGE_HELP = ("a range of amounts, and nlgraph does not guess which one: write one, e.g. `move forward for 2 seconds`; "
               "for as long as something holds, a condition: `move forward until the forward distance is less than 20 "
               "inches`")


def _range_end(words, j: int) -> int | None:
    """Where a range that a number ends at words[j] goes on to ends ("2-3", "2 – 3", "2 to 3" is
    refused by the grammar), or None: a dash and a number, or a number written with its dash ("-3")."""
    if j < len(words) and words[j][0].startswith("-") and words[j][1] == words[j - 1][2]:
        upper = read_number(words, j)
    elif j + 1 < len(words) and words[j][0] in ("-", "–", "—"):
        upper = read_number(words, j + 1)
    else:
        return None
    return upper[1] if upper is not None else None


def _turns_of_a_turn(terms: list[KeyTerm]) -> bool:
    """Whether the number last read is a part of a whole turn that the turn it follows makes ("turn
    left 1.5 turns", "turn left 1/4 turn"): not a whole number (`turn left 2 turns` may be two left
    turns) and right after `turn` or its direction (after any other verb, "move forward 2 turn left",
    `turn` is the next verb)."""
    if float(terms[-1].value).is_integer() or len(terms) < 2:
        return False
    if terms[-2].type == "TURN":  # "turn 1.5 turns to the left"
        return True
    # "turn left 1.5 turns", "turn the car left 1/4 turn"
    return terms[-2].type in ("LEFT", "RIGHT", "AROUND") and any(t.type == "TURN" for t in terms[-4:-2])


_TURN_MAKERS = frozenset({"make", "makes", "do", "does", "perform", "performs"})  # "make a quarter turn to the left"
_ROVERS = frozenset({"car", "rover", "robot", "vehicle"})
_ORDINALS = frozenset({"second", "third", "fourth", "fifth", "sixth", "seventh", "eighth", "ninth", "tenth"})
_FIRST_THEN = frozenset({",", "and", "then"})  # "move forward first, then turn left": the first clause, in order
_QUESTION_HELP = ("a question is not an instruction, and nlgraph does not guess the command behind it: to act "
                  "on an answer, test it (`if the car can turn left, turn left`); to give an order, end with a "
                  "full stop")
_BY_HELP = ("after a motion, `by` asks for an amount, and none follows it here: say how far, e.g. `turn left by 30 degrees` or "
            "`move forward by 10 inches`")
_AMOUNT_PRONOUN_HELP = ("after a motion, `{word}` would be an amount nlgraph cannot find (a measured distance is not "
                        "an amount to drive): say how far, e.g. `move forward 10 inches`, or until when, e.g. "
                        "`move forward until the forward distance is less than 20 inches`")
_PERFECT_HELP = ("`{word} {done}` tells what has happened; nlgraph gives orders and tests what is true now: write "
                 "the order (`turn left`), or the condition as it is now (`if the forward distance is less than "
                 "20 inches`)")
_NOUN_HELP = ("after `{before}`, `{word}` names something nlgraph has no key term for, so it is not skipped as filler: "
              "say it another way, or add it to a lexicon file (docs/lexicon.md)")


def _meaningful_filler(words, i: int, terms: list[KeyTerm], acted_before: bool = False,
                       said: str | None = None) -> str | None:
    """Why the filler word at words[i] carries meaning here and must not be skipped, or None.
    A correctly spelt word is refused, never read as a misspelling of a key term. `acted_before`:
    a sentence before this one in its paragraph (or block) said an action, which `first` could
    ask to come after this one. `said`: the word as written (`First of all` read as `first`)."""
    word = words[i][0]
    following = words[i + 1][0] if i + 1 < len(words) else None
    if i > 0 and words[i - 1][0] in _DETERMINERS and word not in _DETERMINERS and not word.endswith(("'s", "’s")):
        return _NOUN_HELP.format(before=words[i - 1][0], word=word)
    if word in ("here", "there") and terms and (terms[-1].type in _MOTION_WORDS or words[i - 1][0] in ("to", "from")):
        return _PLACE_HELP.format(word=word)  # "go there", "go back to here": to a place, not on and on
    if word in ("it", "that", "this") and len(terms) > 1 and terms[-1].type == "TO" and terms[-2].type in _MOTION_WORDS \
            and words[i - 1][0] == "to":  # ("toward it": the parser's E202 says how to find it)
        return _PLACE_HELP.format(word=f"{words[i - 1][0]} {word}")  # "move forward to it": where, not on and on
    # not after a verb that is its own direction ("reverse": MOVE BACKWARD from one word)
    if word == "direction" and not (terms and terms[-1].type in _DIRECTIONS
                                    and not (len(terms) > 1 and terms[-2].span == terms[-1].span)):
        return _DIRECTION_HELP  # "reverse direction": back up, or turn around?
    if word in ("do", "does") and not terms and following in _SUBJECT_WORDS:
        return _QUESTION_HELP  # "does the car turn left": a question, even without its mark
    in_first_clause = not any(t.type in ("COMMA", "AND") for t in terms)
    if word in ("first", "firstly") and terms and (following is None or following in _CLAUSE_ENDS) and \
            not (in_first_clause and (following in _FIRST_THEN or following is None and not acted_before)):
        # "move forward, measuring the left distance first": before, not after ("Move forward 2 feet
        # first. Then turn left.": the first action already)
        return _FIRST_HELP
    if word in ("first", "firstly") and any(t.type not in ("CAR", "AND") for t in terms) and \
            following is not None and following not in _CLAUSE_ENDS:
        return _FIRST_INSIDE_HELP  # "turn left, first pan the camera right": which runs first?
    if word in ("first", "firstly") and not terms and acted_before:
        return _FIRST_AFTER_HELP.format(word=said or word)  # "Turn left. First, move forward.": which runs first?
    if word == "by" and terms and terms[-1].type in _MOTION_WORDS and \
            not (following in ("a", "an", "itself") or following is not None and read_number(words, i + 1) is not None):
        return _BY_HELP  # "move forward by it": an amount nobody wrote, not on and on
    if word in ("it", "that", "this") and terms and terms[-1].type in _DIRECTION_TYPES and \
            (following is None or following in _CLAUSE_ENDS):
        return _AMOUNT_PRONOUN_HELP.format(word=word)  # "measure the left distance, move forward that"
    if word in ("has", "have", "had") and following is not None and (following.endswith("ed") or following == "been"):
        return _PERFECT_HELP.format(word=word, done=following)  # "the car has turned left": no order
    pair = _PAIRED.get(word)
    if pair is not None and not (following in _CLAUSE_OPENINGS and any(w == pair for w, _, _ in words[i + 2:])):
        return _PAIRED_HELP.format(word=word, pair=pair)
    return None


_WHICH_WALL_HELP = ("after this pan, `the distance to the wall` could be the wall the pan head's sensor faces or the "
                    "wall ahead: write `the left distance`, `the right distance` or `the forward distance`")
_WALL_PLACES = frozenset({"ahead", "in", "on", "behind", "at", "to", "of", "before"})


def _to_a_wall(phrase: tuple[str, ...], meaning: tuple) -> bool:
    """`the distance to the wall` (or from it, or to the obstacle): the forward distance, except
    right after a pan, where it is the wall the pan head's sensor has just been turned to."""
    return phrase[:1] == ("distance",) and phrase[1:2] in (("to",), ("from",)) and meaning == (("VAR", "forward_distance"),)


def measured_last(terms: list[KeyTerm]) -> str | None:
    """The variable the last `get …` among these terms measured."""
    return next((terms[k + 1].value for k in range(len(terms) - 2, -1, -1)
                 if terms[k].type == "GET" and terms[k + 1].type == "VAR"), None)


def _starts_an_action(lexicon: Lexicon, word: str) -> bool:
    """Whether a key term that starts with `word` starts an action (`go`, `turn`, `stop`, …)."""
    return any(lexicon.phrases[phrase][:1] and lexicon.phrases[phrase][0][0] in ACTION_STARTS
               for _, phrase in lexicon.by_first_word.get(word, ()))


def _an_action_at(lexicon: Lexicon, words, j: int) -> bool:
    """Whether an action starts at words[j], after its subject if it has one (`turning left`, `you
    turn left`, `the car turns left`), as the clause after `after` that orders two actions does."""
    while j < len(words) and words[j][0] in _SUBJECT_WORDS:
        j += 1
    return j < len(words) and _starts_an_action(lexicon, words[j][0])


def _it_measured(terms: list[KeyTerm], following: list[str], measured_before: str | None) -> tuple:
    """`it` as what was measured just before, where it can only be that: stored ("measure the left
    distance and store it as the measurement value", "… and set the measurement value to it") or
    compared ("get the left distance and if it is greater than 30 inches, turn left"; at the start
    of a sentence, what the sentences before it in the paragraph measured last: "Measure the left
    distance. If it is greater than 30 inches, turn left."). Anywhere else `it` is filler: "it
    should turn left", "if it can turn left", "if it is more than 30 inches from the wall" (the car)."""
    last = terms[-1].type if terms else None
    if last == "GET" and following[:1] not in (["as"], ["in"]):
        return _it_tested(terms)
    measured = measured_last(terms)
    opening = [t.type for t in terms[:-1] if t.type not in ("OTHERWISE", "AND", "COMMA")]
    if measured is None and (opening in ([], ["SET", "VAR"]) or not any(t.type == "VAR" for t in terms)):
        # at the sentence's start: "If it …", "Otherwise, if it …", "Then store it …", "Set the measurement value to it";
        # after actions that name no quantity: "Move forward until it is less than 10 inches", as in one sentence
        measured = measured_before
    # "If it isn't, turn right" is `otherwise`, whatever `it` is
    compared = last in CONDITION_WORDS and following[:1] in (["is"], ["isn't"], ["stays"]) \
        and following[1 + (following[1:2] == ["not"]):][:1] not in ([","], [";"], []) \
        and not {"able", "unable", "from", "away"} & set(following)  # the car: "if it is able to turn left"
    if measured is None:
        return ((REFUSED, _IT_COMPARED_HELP),) if compared else ()
    stored = last == "SET" or last == "TO" and len(terms) >= 3 and terms[-2].type == "VAR" and terms[-3].type == "SET" \
        or last in ("GET", "KEEP") and following[:1] in (["as"], ["in"])  # "… and remember (keep) it as …"
    return (("VAR", measured),) if stored or compared else ()


_IT_COMPARED_HELP = ("`it` here stands for a quantity, and nothing just before names one it can only be (a reading "
                     "measured, or the one quantity a condition tested): name it, e.g. "
                     "`if the forward distance is more than 30 inches`")


def _it_tested(terms: list[KeyTerm]) -> tuple:
    """`measure it` in a sentence whose condition names one quantity: that quantity ("while the
    left distance is less than 40 inches, measure it and move forward"). With none or two quantities
    it is an error, never a guess."""
    start = _last_condition(terms)
    named = {t.value for t in terms[start:] if t.type == "VAR"} if start is not None else set()
    if len(named) == 1:
        return (("VAR", named.pop()),)
    if not named and measured_last(terms):  # "measure the left distance and remember it": kept where?
        return ((REFUSED, "`it` is what was just measured, and a reading is kept only in the measurement value: "
                 "say so, `remember it as the measurement value`"),)
    return ((REFUSED, "`it` here stands for what to measure, and the sentence names "
             + ("two quantities it could be" if named else "none it could be") + ": name the reading, e.g. "
             "`measure the left distance`"),)


_HELD_HELP = ("a distance to hold is a number or a stored value, not a reading taken again as the rover moves: "
              "store the reading (`set the measurement value to the left distance`), then hold it: `follow the left "
              "wall using the measurement value`")
_MEASURED_HELP = ("this stands for what was measured just before, and here nothing was, or it could be "
                  "read another way: name the reading, e.g. `the left distance`")


def _turn_back(terms: list[KeyTerm], before: Before) -> tuple[tuple[str, str], ...] | None:
    """`turn back` is a half turn, except after a turn to one side ("turn left, then turn back":
    a half turn, or back to the right?) or a pan (the camera back, or the car around?): refused."""
    going = ends_going(terms, before.going)
    panned = any(t.type == "CAMERA" for t in terms) or before.panned and going == before.going
    if panned:
        return ((REFUSED, _TURN_BACK_PANNED_HELP),)
    if going is not None and going[0] == "TURN" and going[1] in ("LEFT", "RIGHT"):
        side = going[1].lower()
        return ((REFUSED, _TURN_BACK_HELP.format(side=side, other="right" if side == "left" else "left")),)
    return None


def _time_just_said(terms: list[KeyTerm]) -> bool:
    """The terms end with a time that no `for` says is how long the action lasts (`turn left 2 seconds`);
    a wait's time is both (`wait 3 seconds after you see the ball` runs the same either way)."""
    return len(terms) >= 2 and terms[-2].type == "NUMBER" and terms[-1].type == "SECONDS" and \
        not (len(terms) >= 3 and terms[-3].type in ("FOR", "WAIT"))


def _is_unit(meaning) -> bool:
    return meaning is not None and len(meaning) == 1 and meaning[0][0] in UNIT_TYPES


def keyterms(sentence: Sentence, source: Source, lexicon: Lexicon,
             replaced: dict[int, str] | None = None, before: Before = NOTHING_BEFORE) -> list[KeyTerm]:
    """The key terms of one sentence; words that are neither key terms nor filler come out as
    UNKNOWN terms. `replaced` reads the word at a given offset (within the sentence) as another
    word: the correction stage uses it to try what a misspelt word may have meant; an empty one
    leaves the word out.
    `before` is what the sentences before it said that `it` and `again` may refer to."""
    base = sentence.span.start
    if "\n" in sentence.text:
        def span_of(start: int, end: int) -> Span:
            return source.span(base + start, base + end)
    else:  # one line: columns follow from the sentence's own position
        line, column = sentence.span.line, sentence.span.column

        def span_of(start: int, end: int) -> Span:
            return Span(base + start, base + end, line, column + start, line, column + end)
    words = words_of(sentence.text)
    if replaced:
        words = [(replaced.get(start, word), start, end) for word, start, end in words if replaced.get(start, word)]
    if words and words[-1][0] in {".", "!"}:
        words = words[:-1]
    if "'" in sentence.text or "’" in sentence.text:
        words = _uncontracted(words)
    if words and words[0][0] in ("first", "to", "before"):
        words = _first_said_otherwise(words)
    lowered = sentence.text.lower()
    if "steps" in lowered or "increments" in lowered:
        words = _steps_at_a_time(words)
    terms: list[KeyTerm] = []
    i = 0
    while i < len(words):
        first = words[i][0]
        if first in FRACTIONS:
            k = i + 2 if i + 1 < len(words) and words[i + 1][0] == "of" else i + 1
            if k + 1 < len(words) and words[k][0] in ("a", "an") and (
                    _is_unit(lexicon.phrases.get((words[k + 1][0],))) or words[k + 1][0] in _WHOLE_TURNS):
                span = span_of(words[i][1], words[k][2])  # "half a second", "a quarter of an inch", "half a turn"
                terms.append(KeyTerm("NUMBER", repr(FRACTIONS[first]), span, source.text[span.start:span.end]))
                i = k + 1
                continue
        if first in ("make", "makes") and [w for w, _, _ in words[i + 1:i + 2]] == ["the"] and i + 3 < len(words) \
                and words[i + 2][0] in _ROVERS and _starts_an_action(lexicon, words[i + 3][0]):
            i += 3  # "make the car turn left": the order passed on (not `make the car speed …`, a set)
            continue
        if first in _TURN_MAKERS and [w for w, _, _ in words[i + 1:i + 2]] in (["a"], ["one"]) and \
                i + 3 < len(words) and words[i + 2][0] in _TURN_PARTS and words[i + 3][0] in _WHOLE_TURNS:
            terms.append(KeyTerm("TURN", "turn", span_of(words[i][1], words[i][2]), words[i][0]))
            i += 1  # "make a quarter turn to the left": the turn is the verb
            continue
        number = read_number(words, i) if first[0].isdigit() or first[0] in "-." or first in NUMBER_WORDS \
            or first == "a" and words[i + 1:i + 2] and words[i + 1][0] == "hundred" else None
        if number is not None and first == "one" and _again_phrase(words, i):
            number = None  # "one more time": `again`
        if number is not None:
            value, j = number
            upper = _range_end(words, j)
            if upper is not None:  # "2-3 seconds", "2 – 3 feet": which one?
                span = span_of(words[i][1], words[upper - 1][2])
                terms.append(KeyTerm(REFUSED, _RANGE_HELP, span, source.text[span.start:span.end]))
                i = upper
                continue
            span = span_of(words[i][1], words[j - 1][2])
            terms.append(KeyTerm("NUMBER", repr(value), span, source.text[span.start:span.end]))
            i = j
            continue
        word, start, end = words[i]
        if word in ("a", "an") and i + 1 < len(words) and _is_unit(lexicon.phrases.get((words[i + 1][0],))):
            span = span_of(start, end)  # "wait a second", "move forward a foot": one of the unit
            value = 1.0
            if [w for w, _, _ in words[i + 2:i + 5]] == ["and", "a", "half"]:
                value = 1.5  # "a foot and a half": the half follows the unit
                words = words[:i + 2] + words[i + 5:]
            terms.append(KeyTerm("NUMBER", repr(value), span, source.text[span.start:span.end]))
            i += 1
            continue
        if terms and terms[-1].type == "NUMBER" and lexicon.phrases.get((word,)) == (("TIMES", "times"),):
            counted = terms.pop()  # "3 times" is one count
            last = span_of(start, end)
            span = counted.span.to(last)
            terms.append(KeyTerm("COUNT", counted.value, span, source.text[span.start:span.end]))
            i += 1
            continue
        if word == "at" and [w for w, _, _ in words[i + 1:i + 3]] == ["a", "time"] and terms and \
                terms[-1].type in ("DEGREES", "INCHES", "SECONDS"):
            # "turn right 5 degrees at a time until …", "look for the ball by turning right 5 degrees at a time": each pass
            if any(_says_until_when(words, j) for j in range(len(words))) or \
                    any(t.type in ("SEARCH_BY", "WHILE", "UNTIL") for t in terms):
                if len(terms) > 3 and terms[-3].type == "COMMA" and terms[-4].type in _DIRECTION_TYPES \
                        and words[i + 3:i + 4] and words[i + 3][0] == ",":
                    # "turn right, 5 degrees at a time, until …": the step set off by commas is the turn's
                    del terms[-3]
                    i += 1
                drive = next((k for k in range(len(terms) - 1, -1, -1) if terms[k].type in ACTION_STARTS), None)
                if drive is not None and terms[drive].type == "MOVE":  # a drive kept up, as `keep moving` says
                    drive -= 1 if drive and terms[drive - 1].type == "CAR" else 0
                    span = span_of(start, words[i + 2][2])
                    terms.insert(drive, KeyTerm("KEEP", "keep", span, source.text[span.start:span.end]))
                i += 3
                continue
            span = span_of(start, words[i + 2][2])
            terms.append(KeyTerm(REFUSED, _AT_A_TIME_HELP, span, source.text[span.start:span.end]))
            i += 3
            continue
        if word == "away" and terms and terms[-1].type == "INCHES":  # "20 inches away": how far, not where
            i += 1
            continue
        said_again = _again_phrase(words, i) if word in _AGAIN_STARTS else 0
        if said_again and _in_a_condition(terms):  # "until you see the ball again": lost, then found again?
            span = span_of(start, words[i + said_again - 1][2])
            terms.append(KeyTerm(REFUSED, _AGAIN_IN_A_CONDITION_HELP, span, source.text[span.start:span.end]))
            i += said_again
            continue
        if said_again and _again_adds_nothing(terms, words, i + said_again - 1):  # "turn left 90 degrees again"
            final = i + said_again - 1
            span = span_of(start, words[final][2])
            written = source.text[span.start:span.end]
            refusal = _again_without_amount(terms, words, final, before.bare_motions, " ".join(written.lower().split()))
            if refusal:
                terms.append(KeyTerm(REFUSED, refusal, span, written))
            i += said_again
            continue
        if word == "another" and terms and i + 1 < len(words) and read_number(words, i + 1) is not None:
            i += 1  # "move forward for another 2 seconds": 2 seconds more, as without it
            continue
        if word == "more" and terms and terms[-1].type == "NUMBER" and i + 1 < len(words) and \
                _unit_of(words[i + 1][0], lexicon) in UNIT_TYPES:
            i += 1  # "move forward for 2 more seconds": as `another 2 seconds`
            continue
        if word == "full" and i + 1 < len(words) and words[i + 1][0] in _WHOLE_TURNS and (
                terms and terms[-1].type == "NUMBER" or i and words[i - 1][0] == "a"):
            turns = terms.pop() if terms and terms[-1].type == "NUMBER" else None  # "one full turn", "a full turn"
            span = turns.span.to(span_of(start, end)) if turns else span_of(words[i - 1][1], end)
            terms.append(KeyTerm("NUMBER", turns.value if turns else "1.0", span, source.text[span.start:span.end]))
            i += 1
            continue
        if word in _WHOLE_TURNS and terms and terms[-1].type == "NUMBER" and (
                _TURN_PARTS & set(terms[-1].text.lower().split()) or word in _REVOLUTIONS or _turns_of_a_turn(terms)):
            span = span_of(start, end)  # "turn left half a turn", "a quarter turn": a fraction of 360 degrees
            terms.append(KeyTerm("DEGREES", "deg*360", span, word))
            i += 1
            continue
        if word in _ORDINALS and not terms and i + 1 < len(words) and words[i + 1][0] == ",":
            i += 1  # "Second, turn left.": the step's place in a list, as `First,` is
            continue
        if word == "once" and terms and (i + 1 == len(words) or words[i + 1][0] in _ONCE_ENDS):
            i += 1  # "turn left once": one time, as without it
            continue
        if word in _AFTER_NUMBER and terms and terms[-1].type == "NUMBER" and (
                not _closes_a_quote(source.text, base + words[i][1])
                or len(terms) > 1 and terms[-2].value == "in*12"):  # the inches of `"… 2' 6""`
            span = span_of(start, end)
            terms.extend(KeyTerm(t, v, span, word) for t, v in _AFTER_NUMBER[word])
            i += 1
            continue
        matched = False
        for n, phrase in lexicon.by_first_word.get(word, ()):
            if n > 1 and (i + n > len(words) or words[i + 1][0] != phrase[1]  # (the second word rules most out)
                          or any(words[i + m][0] != phrase[m] for m in range(2, n))):
                continue
            meaning = lexicon.phrases[phrase]
            pronoun = not meaning and word in ("it", "that", "this") and n == 1
            if pronoun and terms and terms[-1].type == "SEE" and (before.ball or any(t.type == "BALL" for t in terms)):
                meaning = (("BALL", "ball"),)  # "… until the ball is in sight. Stop when you see it."
            elif pronoun or meaning and meaning[0][0] == "MEASURED":  # "save that reading as …"
                meaning = _it_measured(terms, [w for w, _, _ in words[i + n:]], before.measured) or \
                    (() if pronoun else ((REFUSED, _HELD_HELP if terms and terms[-1].type == "USING" else _MEASURED_HELP),))
                if meaning and meaning[0][0] == "VAR" and terms[-1].type in ("GET", "KEEP") and words[i + n:i + n + 1] \
                        and words[i + n][0] in ("as", "in"):
                    # "remember it as …", "keep it as …": what was just measured is stored, not measured again
                    terms[-1] = KeyTerm("SET", "set", terms[-1].span, terms[-1].text)
            refusal = _meaningful_filler(words, i, terms, before.acted, sentence.text[words[i][1]:words[i][2]]) \
                if not meaning and n == 1 else None
            if refusal is not None:
                meaning = ((REFUSED, refusal),)
            if phrase == ("if", "not") and i + n < len(words) and words[i + n][0] != ",":
                meaning = (("UNLESS", "if not"),)  # "if not C, A" is "unless C, A"; see _if_not
            if len(meaning) == 1 and meaning[0][0] == "AND" and {"done", "finished"} & set(phrase) and \
                    any(t.type in _BLOCK_HEADS for t in terms):
                meaning = ((REFUSED, _DONE_IN_BLOCK_HELP),)  # after the loop, or after its last action?
            if meaning == (("AROUND", "around"),) and _roughly(words, i + n):
                # "turn about 45 degrees": roughly, not a half turn ("move forward about 2 feet": roughly too)
                meaning = ((REFUSED, _ABOUT_A_NUMBER if any(t.type == "TURN" for t in terms) else _ABOUT_AN_AMOUNT),)
            if phrase == ("turn", "back"):
                meaning = _turn_back(terms, before) or meaning
            if phrase[0] == "behind" and terms and terms[-1].type == "MOVE":
                meaning = ((REFUSED, _BEHIND_A_MOTION),)  # "go behind the car": to a place, or backward?
            if phrase == ("after",) and _time_just_said(terms) and not _an_action_at(lexicon, words, i + 1):
                # "stop 3 seconds after you see the ball": later, or for so long? (before an action, "move
                # forward 3 seconds after turning left", `after` orders the two, and the time is the drive's)
                meaning = ((REFUSED, _TIME_AFTER_HELP),)
            span = span_of(words[i][1], words[i + n - 1][2])
            text = source.text[span.start:span.end]
            if meaning and meaning[0][0] == REFUSED and phrase == ("distance",) or \
                    _to_a_wall(phrase, meaning) and (i + n == len(words) or words[i + n][0] not in _WALL_PLACES):
                side = side_looked_at(terms, before.panned)  # "look right and measure the distance (to the wall)"
                if side:
                    meaning = (("VAR", f"{side}_distance"),)
                elif phrase != ("distance",) and terms[-1:] and terms[-1].type == "GET" and \
                        panned_to_a_side(terms):  # "look left and right and measure the distance to the wall"
                    meaning = ((REFUSED, _WHICH_WALL_HELP),)
            found = [KeyTerm(t, v, span, text) for t, v in meaning]
            if meaning and meaning[0][0] == "AND" and word != "and" and terms and terms[-1].type == "CAR":
                terms[-1:-1] = found  # "the car should then turn left" is "then the car should turn left"
            else:
                terms.extend(found)
            i += n
            matched = True
            break
        if matched:
            continue
        if word == "(" and terms and terms[-1].type in UNIT_TYPES and \
                _amount_of_a_kind(words, i + 1, terms[-1].type, lexicon):
            # "2 feet (6 inches)": a bracket is no key term, so the two would be read as one amount
            terms.append(KeyTerm(REFUSED, NOT_A_COMPOUND_HELP, span_of(start, end), word))
            i += 1
            continue
        if word == "?":  # "did the car turn left?" is no order to turn left
            span = span_of(start, end)
            terms.append(KeyTerm(REFUSED, _QUESTION_HELP, span, word))
        elif word == "but" and _in_a_comparison(terms) and i + 1 < len(words) and words[i + 1][0] in _COMPARES:
            # "more than 30 inches but less than 50 inches": both hold; elsewhere `but` may reorder
            # ("move forward 2 feet, but first turn left") and stays unknown
            span = span_of(start, end)
            terms.append(KeyTerm("CAND", "and", span, source.text[span.start:span.end]))
        elif word not in QUIET:
            span = span_of(start, end)
            terms.append(KeyTerm(UNKNOWN, word, span, source.text[span.start:span.end]))
        i += 1
    terms = rewrite(walls_where_looked(measured_where_looked(terms, before.panned), before.panned))
    terms = in_the_order_they_happen(at_the_same_time(terms, source.text), source.text, before.going)
    terms = kept_together(kept_going(the_other_way(terms, before.going), before.going))
    # "If C, turn around. Otherwise go back 1 foot.": the other branch, where the rover did not turn
    return back_after_turning_around(terms, before.turned_around and terms[:1] != [] and terms[0].type != "OTHERWISE")


_COMPARES = frozenset({"less", "more", "greater", "fewer", "under", "over", "above", "below", "at", "not", "no",
                       "smaller", "larger", "bigger", "closer", "farther", "further", "equal"})


def _in_a_comparison(terms: list[KeyTerm]) -> bool:
    """Whether the sentence so far ends inside a condition's comparison (`if the left distance is
    more than 30 inches`), no action begun after it."""
    start = _last_condition(terms)
    return start is not None and terms[-1].type in ("INCHES", "NUMBER", "SECONDS", "DEGREES", "PERCENT") and \
        not any(t.type in ACTION_STARTS for t in terms[start + 1:])



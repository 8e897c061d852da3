"""Key-term tokens → Lark parse tree (LALR, strict), with errors turned into located diagnostics.

When a sentence fits a form except for a few extra words, the extra words are dropped and the
closest match compiles with a warning (thesis §6.2) — but only words that can never change what a
sentence means (the car, the camera, `is`, `to`, `than`, …). A negation, number, unit,
direction, side, repetition word, conjunction, condition word or subject is never dropped.
"""

from __future__ import annotations

import hashlib
import os
from functools import lru_cache

import lark
from lark import Lark, Token
from lark.exceptions import UnexpectedInput, UnexpectedToken, VisitError
from lark.lexer import Lexer

from nlgraph.data import read_data
from nlgraph.diagnostics import CompileError, Diagnostic, Source, Span, fail, warn
from nlgraph.grammar.terms import KeyTerm

if int(lark.__version__.split(".")[0]) < 1:  # lark-parser 0.x (the ROS 2 wheels' dependency) wrote over lark
    raise ImportError(f"nlgraph needs lark 1.2 or newer, but lark-parser {lark.__version__} has been installed over it "
                      "(the ROS 2 wheels depend on it): pip install --force-reinstall --no-deps 'lark>=1.2'")

ACTION_STARTS = {"MOVE", "TURN", "PAN", "STOP", "GET", "SET", "AVOID", "FOLLOW", "VEER", "WAIT"}
# Words that may be dropped to reach the closest sentence form: they never change what a
# sentence means (a dropped NOT, number or direction would).
DROPPABLE = {"is", "to", "for"}  # as written, alone: never THAN ("is than 30 inches" lost its comparison word), nor
# `is not` (a negation), nor a term a reading copied from other words (`do that` for the condition's action)
DESTINATIONS = {"toward", "towards", "into", "to face"}  # a TO that names where to go: "drive toward it" is not "drive"
MAX_DROPS = 2
# where an action begins: after a separator or a conditional's words
ACTION_BOUNDARIES = {"COMMA", "AND", "IF", "WHILE", "UNTIL", "WHEN", "OTHERWISE", "ALSO"}

DESCRIBE = {
    "CAR": "the car", "CAMERA": "the camera", "OBSTACLE": "`wall`/`obstacle`", "BALL": "`ball`",
    "MAZE": "`maze`", "FORWARD": "`forward`", "BACKWARD": "`backward`", "AROUND": "`around`",
    "LEFT": "`left`", "RIGHT": "`right`", "UP": "`up`", "DOWN": "`down`", "CENTER": "`center`",
    "TURN": "`turn`", "PAN": "`pan`", "MOVE": "`move`", "STOP": "`stop`", "VEER": "`veer`",
    "WAIT": "`wait`", "GET": "`get`", "SET": "`set`", "FOLLOW": "`follow`", "AVOID": "`avoid`",
    "SECONDS": "`seconds`", "INCHES": "`inches`", "DEGREES": "`degrees`", "PERCENT": "`percent`",
    "GREATER": "`greater`", "LESS": "`less`", "EQUAL": "`equal`", "ATLEAST": "`at least`",
    "ATMOST": "`at most`", "THAN": "`than`", "UNTIL": "`until`", "WHILE": "`while`",
    "WHEN": "`when`", "IF": "`if`", "OTHERWISE": "`otherwise`", "ALSO": "`also`", "CAN": "`can`",
    "EXISTS": "`there is`", "IS": "`is`", "HIT": "`hit`", "SEE": "`see`", "NOT": "`not`",
    "VAR": "a quantity such as `the left distance`", "NUMBER": "a number", "COMMA": "a comma",
    "AND": "`and`", "FOR": "`for`", "TO": "`to`", "FROM": "`from`", "USING": "`using`", "AS": "`as`", "ORMORE": "`or more`",
    "OR": "`or`", "CAND": "`and`", "UNLESS": "`unless`", "KEEP": "`keep`", "REPEAT": "`repeat`", "TIMES": "`times`",
    "COUNT": "a count such as `3 times`", "PACE": "a speed such as `slowly`", "UNKNOWN": "an unknown word",
    "PHRASE": "a phrase defined in the mission",
    "$END": "the end of the sentence",
}

EXAMPLES = {
    "MOVE": "move forward for 2 seconds", "TURN": "turn the car right 5 degrees",
    "PAN": "pan the camera left", "STOP": "stop", "GET": "get the left distance",
    "SET": "set the measurement value to the left distance", "AVOID": "the car should avoid the wall",
    "FOLLOW": "follow the right wall using the measurement value", "VEER": "veer left",
    "WAIT": "wait for 2 seconds",
    "IF": "if the left distance is greater than 30 inches, turn the car left",
    "WHILE": "while the forward distance is greater than 30 inches, move forward",
    "UNTIL": "until the camera sees the orange ball, turn the car right 5 degrees",
    "WHEN": "when the car is 30 inches from the wall, stop",
    "OTHERWISE": "otherwise if the car can turn right, turn the car right",
}


class _KeyTermLexer(Lexer):
    """Feeds ready-made key-term tokens to Lark (the text was already tokenized).

    Uses the lexer interface that receives the lexer state (a cursor over our token list)."""

    __future_interface__ = 1

    def __init__(self, lexer_conf):
        pass

    def lex(self, lexer_state, parser_state):
        return map(term_token, lexer_state.text)


class TermToken(Token):
    """A Lark token that keeps its key term; its positions are the term's character span, so a
    rule's `meta` is the span of the words it covers."""

    __slots__ = ("term",)
    term: KeyTerm


def term_token(term: KeyTerm) -> TermToken:
    # the fields Lark's Token constructor sets, set directly: this runs once per word compiled
    span = term.span
    token = str.__new__(TermToken, term.value)
    token.type = term.type
    token.value = term.value
    token.start_pos, token.end_pos = span.start, span.end
    token.line, token.column, token.end_line, token.end_column = span.line, span.column, span.end_line, span.end_column
    token.term = term
    return token


def take_paces(terms: list[KeyTerm]) -> tuple[list[KeyTerm], list[tuple[float, Span]]]:
    """Speed phrases ("slowly", "at half speed", "at 30 percent [speed]") out of the token list,
    with the speed (percent of top speed) and span of each; they are attached to a motion after
    parsing, so they may stand before, inside or after the motion they modify."""
    if not any(t.type in ("PACE", "USING") for t in terms):
        return terms, []
    kept: list[KeyTerm] = []
    paces: list[tuple[float, Span]] = []
    i = 0
    while i < len(terms):
        term = terms[i]
        if term.type == "PACE":
            paces.append((float(term.value), term.span))
            i += 1
            continue
        if (term.type == "USING" and i + 2 < len(terms) and terms[i + 1].type == "NUMBER"
                and terms[i + 2].type == "PERCENT"):
            end = i + 3
            if end < len(terms) and terms[end].type == "VAR" and terms[end].value == "speed":
                end += 1
            last = terms[end - 1].span
            value = float(terms[i + 1].value)
            span = term.span.to(last)
            if not 0 < value <= 100:
                raise CompileError([fail("E302", f"a speed must be between 1 and 100 percent, not {value:g}",
                                         span, "write e.g. `move forward at 30 percent`")])
            paces.append((value, span))
            i = end
            continue
        kept.append(term)
        i += 1
    return kept, paces


CONDITION_STARTS = {"IF", "WHILE", "UNTIL", "WHEN", "UNLESS"}
VERBS = ACTION_STARTS | {"KEEP", "REPEAT"}


def condition_conjunctions(terms: list[KeyTerm]) -> list[KeyTerm]:
    """Tell an `and` that joins two conditions (CAND) from one between actions (AND): inside a
    condition, `and` joins conditions unless an action follows it ("if C and D, …" vs
    "move until C and stop")."""
    if not any(t.type == "AND" for t in terms):
        return terms
    out = list(terms)
    inside = False
    for k, term in enumerate(terms):
        kind = term.type
        if kind in CONDITION_STARTS:
            inside = True
        elif kind == "COMMA" or (kind in VERBS and (k == 0 or terms[k - 1].type not in ("CAN", "NOT"))):
            inside = False
        elif kind == "AND" and inside and term.text.lower() in ("and", "&"):
            following = terms[k + 1].type if k + 1 < len(terms) else None
            after = terms[k + 2].type if k + 2 < len(terms) else None
            if following in VERBS or (following == "CAR" and after in VERBS):
                inside = False
            else:
                out[k] = KeyTerm("CAND", term.value, term.span, term.text)
    return out


def accepted_after(prefix: list[KeyTerm]) -> frozenset[str] | None:
    """The token types the grammar can take after `prefix` (None when the prefix itself does not
    fit any sentence form). `$END` stands for the end of the sentence."""
    # (the ignores: lark-parser 0.12, which the ROS 2 wheels pull in, ships stubs of the old API)
    interactive = make_parser().parse_interactive([])  # type: ignore[arg-type, unused-ignore]
    try:
        for term in condition_conjunctions(take_paces(prefix)[0]):
            interactive.feed_token(term_token(term))
    except (UnexpectedInput, CompileError):
        return None
    return _state_tokens(interactive)


def _state_tokens(interactive) -> frozenset[str]:
    """Exactly the tokens the parser could take next (what Lark's `accepts()` answers), found by
    running the LALR tables on a copy of the state stack alone: no values, no callbacks, no copy
    of the whole parser per candidate token."""
    state = interactive.parser_state
    table = state.parse_conf.parse_table.states
    accepted = set()
    for token in table[state.position]:
        if not (token.isupper() or token == "$END"):
            continue  # a rule's goto, not a token
        stack = list(state.state_stack)
        while True:
            entry = table[stack[-1]].get(token)
            if entry is None:
                break
            action, arg = entry
            if action.name == "Shift":
                accepted.add(token)
                break
            if arg.expansion:
                del stack[-len(arg.expansion):]
            goto = table[stack[-1]].get(arg.origin.name)
            if goto is None:
                break
            if token == "$END" and goto[1] == state.parse_conf.end_state:
                accepted.add(token)  # the whole sentence reduced: it may end here
                break
            stack.append(goto[1])
    return frozenset(accepted)


def _cache_file(grammar: str, transformer_class) -> str | bool:
    """Where Lark keeps the analysed grammar between runs (building the LALR tables costs about
    0.1 s at every start otherwise): a private folder in the user's cache, named by a hash of the
    grammar; False (no cache) when there is no such folder or NLGRAPH_NO_CACHE is set."""
    if os.environ.get("NLGRAPH_NO_CACHE"):
        return False
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    folder = os.path.join(base, "nlgraph")
    try:
        os.makedirs(folder, mode=0o700, exist_ok=True)
    except OSError:
        return False
    if not os.access(folder, os.W_OK):
        return False
    key = hashlib.sha256(f"{grammar}|{lark.__version__}|{getattr(transformer_class, '__qualname__', '')}".encode())
    return os.path.join(folder, f"lark-{key.hexdigest()[:20]}.cache")


@lru_cache(maxsize=4)
def make_parser(transformer_class=None) -> Lark:
    """The LALR parser; with a transformer class, the IR is built during parsing (no tree)."""
    grammar = read_data("grammars", "mission.lark")
    return Lark(grammar, parser="lalr", lexer=_KeyTermLexer, strict=True, maybe_placeholders=True,  # type: ignore[call-arg, unused-ignore]
                transformer=transformer_class() if transformer_class else None,
                cache=_cache_file(grammar, transformer_class))


_GROUPS = (("an action (`move`, `turn`, `stop`, `follow`, …)", ACTION_STARTS | {"KEEP", "PHRASE", "CENTER"}),
           ("a condition word (`if`, `while`, `until`, `when`, …)", {"IF", "WHILE", "UNTIL", "WHEN", "UNLESS"}))


_BARE = frozenset({"FORWARD", "BACKWARD", "LEFT", "RIGHT", "AROUND", "UP", "DOWN"})

# what a number after each verb can be counted in, for the missing-unit error
_UNITS_OF = {"TURN": "a unit: `degrees` (or `seconds`, for a timed turn)",
             "MOVE": "a unit: `inches` (or `feet`, `cm`, …) or `seconds`",
             "VEER": "a unit: `seconds` or `inches`", "WAIT": "a unit: `seconds`", "STOP": "a unit: `seconds`",
             "SET": "a unit: `inches` for a distance, `percent` for the speed"}
_UNIT_TOKENS = frozenset({"DEGREES", "INCHES", "SECONDS", "PERCENT"})


def describe_expected(expected) -> str:
    """What the grammar could take, in words: big families by name, the rest one by one."""
    # (WHICHEVER is an `or` the token pass makes only where it fits: never worth suggesting)
    wanted = {t for t in expected if not t.startswith("__") and t not in ("UNKNOWN", "WHICHEVER")}
    names = []
    for name, members in _GROUPS:
        if len(wanted & members) >= 3:
            names.append(name)
            wanted -= members
    if names[:1] == [_GROUPS[0][0]]:
        wanted -= _BARE  # a bare direction is an action said short ("forward 2 seconds", "…, then right")
    listed = sorted({DESCRIBE.get(t, t) for t in wanted})
    if len(listed) > 8:
        listed = listed[:8] + ["…"]
    return ", ".join(names + listed)


# "Move forward 2 feet and turn left. Repeat this 3 times.": 3 times in all, or 3 more? nlgraph
# does not look back for what `repeat` repeats
REPEAT_WHAT_HELP = ("`repeat` repeats the actions written with it, not the sentences before it (would that be 3 times "
                    "in all, or 3 more?): write them in the same sentence, e.g. `repeat 3 times: move forward 2 feet, "
                    "turn left`, or on lines indented under `repeat 3 times:`")


def _diagnose(error: UnexpectedInput, terms: list[KeyTerm], sentence_span: Span, source: Source) -> Diagnostic:
    token = getattr(error, "token", None)
    expected = set(getattr(error, "expected", ()) or ())
    if isinstance(error, UnexpectedToken) and error.interactive_parser is not None:
        expected = set(_state_tokens(error.interactive_parser)) or expected
    expected.discard("$END") if token is not None and token.type != "$END" else None
    first = terms[0].type if terms else None
    example = EXAMPLES.get(first or "", None)
    help_text = f"a sentence of this kind reads like: `{example}`" if example else None
    if token is None or token.type == "$END":
        last = terms[-1]
        end = sentence_span.end
        span = source.span(last.span.start, last.span.end)
        wanted = {t for t in expected if t != "$END"}
        what = describe_expected(wanted) if wanted else "more words"
        verb = next((t.type for t in reversed(terms) if t.type in _UNITS_OF), None)
        if last.type == "NUMBER" and verb is not None and _UNIT_TOKENS & wanted:
            what = _UNITS_OF[verb]  # "turn left 90": degrees or seconds, not inches or percent
        if last.type == "REPEAT":  # "Turn left. Repeat that."
            help_text = REPEAT_WHAT_HELP
        return fail("E203", f"missing information: after `{last.text}` the sentence needs {what}",
                    span, help_text or f"complete the sentence at column {source.position(end)[1]}")
    assert isinstance(token, TermToken), "the parser reads only key-term tokens"
    term = token.term
    here = terms.index(term) if term in terms else 0
    before = terms[here - 1] if here > 0 else None
    if before is not None and before.type in ("OR", "CAND") and token.type not in ("VAR", "CAR", "CAMERA", "BALL",
                                                                                    "OBSTACLE", "EXISTS"):
        # "… or, stop": the conjunction is what is wrong, not the word after it
        return fail("E203", f"missing information: `{before.text}` must be followed by another condition",
                    before.span, f"finish the condition, e.g. `{before.text} the camera sees the ball`, or remove "
                    f"`{before.text}`")
    refused = _what_the_rover_cannot_do(term, token.type, terms, here, source)
    if refused is not None:
        return refused
    at = term.span.start
    if token.type == "COMMA" and source.text[at - 1:at].isdigit() and source.text[at + 1:at + 2].isdigit():
        head, tail = source.text[:at], source.text[at:]
        whole = head[len(head.rstrip("0123456789,")):] + tail[:len(tail) - len(tail.lstrip("0123456789,"))]
        return fail("E202", f"`{whole}`: a comma inside a number is a decimal comma or a misplaced thousands separator, "
                    "and nlgraph does not guess which", term.span,
                    f"write a decimal point (`{whole.replace(',', '.', 1)}`), or group thousands by three (`1,000`)")
    if token.type in ACTION_STARTS and ({"COMMA", "AND"} & expected):
        here = terms.index(term)
        action_start = here - 1
        while action_start > 0 and terms[action_start - 1].type not in ACTION_BOUNDARIES \
                and terms[action_start].type not in ACTION_STARTS:  # back to the action's verb, not its condition
            action_start -= 1
        if action_start > 0 and terms[action_start - 1].type == "CAR":
            action_start -= 1  # "the car should turn left"
        previous = source.text[terms[action_start].span.start:terms[here - 1].span.end]
        following = source.text[term.span.start:sentence_span.end].rstrip(" .!?\n")
        return fail("E201", f"actions are not separated: put a comma between `{previous}` and `{term.text}`",
                    term.span, f"write `{previous}, {following}`; each action in a list needs a comma")
    if before is not None and before.type == "REPEAT":  # "repeat the above", "repeat the last step"
        help_text = REPEAT_WHAT_HELP
    return fail("E202", f"`{term.text}` does not fit here: expected {describe_expected(expected)}",
                term.span, help_text or "see docs/language.md for the sentence forms nlgraph knows")


def _what_the_rover_cannot_do(term: KeyTerm, token_type: str, terms: list[KeyTerm], here: int,
                              source: Source) -> Diagnostic | None:
    """E202 for a motion the rover has no way to make, saying what it can do instead: a sideways
    drive ("go left 2 feet", "move the car to the right") or a pan by an angle or for a time."""
    sideways = terms[here + 1] if token_type == "TO" and here + 1 < len(terms) else term
    mover = next((t for t in reversed(terms[:here]) if t.type != "CAR"), None)
    if mover is not None and mover.type == "MOVE" and sideways.type in ("LEFT", "RIGHT"):
        side = sideways.type.lower()
        return fail("E202", f"`{source.text[mover.span.start:sideways.span.end]}`: the rover drives only forward and "
                    "backward", term.span,
                    f"turn first, then drive: `turn {side}, then move forward 2 feet` (or `veer {side}` to drift "
                    "that way while driving)")
    ball = next((t for t in terms if t.type == "BALL"), None) if token_type == "SEE" and here == 0 else None
    if ball is not None:
        return fail("E202", f"`{source.text[term.span.start:ball.span.end]}`: nlgraph does not search by "
                    "itself", term.span, "say how to look and until when, e.g. `turn right 5 degrees until the camera "
                    "sees the ball` or `follow the maze until you see the ball`")
    head = terms[here - 1] if here else None
    if token_type in ACTION_STARTS and head is not None and head.type in ("WHILE", "WHEN", "UNTIL", "IF", "UNLESS"):
        # "turn left while moving forward", "after you turn right, …": a condition tests readings, not actions
        said = source.text[head.span.start:term.span.end]
        if head.type == "WHILE" and token_type == "PAN":
            return fail("E202", f"`{said}`: a condition tests a reading, the camera or a time, not an action", term.span,
                        "the pan head stays where it was turned, so turn it first: `pan the camera left, then move "
                        "forward`")
        if head.type == "WHILE":
            return fail("E202", f"`{said}`: the rover does one motion at a time, and a condition tests a reading, "
                        "the camera or a time, not an action", term.span,
                        "to bend while driving, `veer left` (or `veer right`); for one motion after the other, say "
                        "them in order: `move forward 2 feet, then turn left`")
        return fail("E202", f"`{said}`: a condition tests a reading, the camera or a time, not an action", term.span,
                    "say the actions in the order they happen: `turn right, then move forward 2 feet`")
    action_verb = next((t for t in reversed(terms[:here]) if t.type in ACTION_STARTS), None)
    timed = token_type == "FOR" and here + 1 < len(terms) and terms[here + 1].type == "NUMBER"
    if (token_type == "NUMBER" or timed) and action_verb is not None and action_verb.type == "PAN":
        return fail("E202", f"`{term.text}`: the pan head takes no angle or time", term.span,
                    "it turns to face left, right or center (the thesis's pan and tilt module), and stays: `pan the "
                    "camera left`")
    return None


def _where_to(kept: list[KeyTerm], term: KeyTerm, source: Source) -> Diagnostic | None:
    """E202 for a `to` that says where to go, which dropping it as a closest match would turn into
    a drive with no end: before a number ("turn left to 45 degrees": a heading? "move forward to 10
    inches": a distance from the wall?), before a wall ("move forward to the wall"), a destination
    word ("drive toward it"), the ball ("go to the ball"; "turn toward the ball" fails at the ball)
    or at the sentence's end ("go to")."""
    here = kept.index(term)
    if term.type == "BALL":
        if here == 0 or kept[here - 1].type != "TO":
            return None
        here, term = here - 1, kept[here - 1]
    following = kept[here + 1:here + 3]
    if following[:1] and following[0].type == "NUMBER":
        return fail("E202", f"`{term.text}` before a number may say where to (a heading, a distance from the wall) "
                    "or how far, so nlgraph does not guess", term.span,
                    "for how far, leave it out (`turn left 45 degrees`); for where to, say until when: `move forward "
                    "until the forward distance is less than 10 inches`")
    if following[:1] and following[0].type in ("LEFT", "RIGHT", "FORWARD", "BACKWARD"):
        following = following[1:]
    if following[:1] and following[0].type == "OBSTACLE":
        return fail("E202", f"`{source.text[term.span.start:following[0].span.end]}` names where to go, and nlgraph "
                    "drives by readings, not to places", term.span, "say when to stop instead: `move forward until "
                    "the forward distance is less than 10 inches` (or `… and stop 10 inches from the wall`)")
    if term.text.lower() in DESTINATIONS or term is kept[-1] or following[:1] and following[0].type == "BALL":
        return fail("E202", f"`{term.text}` names where to go, and nlgraph does not find a place by itself", term.span,
                    "to drive toward the ball, turn until the camera sees it, then drive: `turn right 5 degrees until "
                    "the camera sees the ball. move forward until the forward distance is less than 10 inches`")
    return None


def parse(terms: list[KeyTerm], sentence_span: Span, source: Source, transformer_class=None):
    """Parse one sentence's key terms: (tree or transformed result, warnings).
    Raises CompileError when no sentence form fits."""
    if not terms:
        raise CompileError([fail("E202", "no key terms in this sentence: nothing for the rover to do",
                                 sentence_span, "start with an action or a condition, e.g. `move forward`")])
    parser = make_parser(transformer_class)
    kept = condition_conjunctions(terms)
    dropped: list[KeyTerm] = []
    first_error: Diagnostic | None = None
    while True:
        try:
            tree = parser.parse(kept)  # type: ignore[arg-type, unused-ignore]
        except VisitError as error:  # a callback of an inline transformer refused the sentence
            raise error.orig_exc if isinstance(error.orig_exc, CompileError) else error from None
        except UnexpectedInput as error:
            diagnostic = _diagnose(error, kept, sentence_span, source)
            if first_error is None:
                first_error = diagnostic
            token = getattr(error, "token", None)
            where_to = _where_to(kept, token.term, source) if token is not None and token.type in ("TO", "BALL") else None
            if where_to is not None:  # a `to` that says where to go is never dropped as a closest match
                raise CompileError([where_to]) from None
            if (token is None or token.type == "$END" or token.term.text.lower() not in DROPPABLE
                    or len(dropped) >= MAX_DROPS or diagnostic.code == "E201" or len(kept) <= 1):
                raise CompileError([first_error]) from None
            dropped.append(kept.pop(kept.index(token.term)))
            continue
        warnings = [warn("W103", f"closest match: ignored `{term.text}`, which does not fit this sentence form",
                         term.span, "remove the word to silence this warning") for term in dropped]
        return tree, warnings

"""The paraphrase corpus: every accepted case reads exactly as its golden reading says (the text
`nlgraph explain` prints), and every rejected case fails with its expected code, line and column,
by compile or by the verifier (what `check` calls an error)."""

import re

import pytest
from hypothesis import example, given, settings, strategies as st

from nlgraph.cli.explain import explained_text
from nlgraph.compiler import compile_mission
from nlgraph.ir.explain import explain
from nlgraph.grammar.lexicon import load_lexicon
from nlgraph.grammar.words import words_of
from nlgraph.verify import verify_instructions

from paraphrases import FOLDER, GOLDEN, cases, golden_sections

ACCEPTED = cases(FOLDER / "accepted.txt")
REJECTED = cases(FOLDER / "rejected.txt")
READINGS = golden_sections(GOLDEN / "accepted.explain")


def test_corpus_sizes():
    sentences = sum(max(1, len([line for line in text.splitlines() if line.strip()])) for _, text in ACCEPTED)
    assert len(ACCEPTED) >= 200 and sentences >= 250
    assert len(REJECTED) >= 50


def test_the_readme_counts_the_corpus_as_it_is():
    from conftest import ROOT

    row = next(line for line in (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
               if line.startswith("| `corpus/paraphrases/`"))
    missions = len(list((FOLDER / "missions").glob("*.txt")))
    assert [int(n) for n in re.findall(r"\d+", row)] == [len(ACCEPTED), len(REJECTED), missions]


@pytest.mark.parametrize("name,text", ACCEPTED, ids=[n for n, _ in ACCEPTED])
def test_accepted_reading(name, text):
    compiled = compile_mission(text, name)
    assert compiled.ok, [d.message for d in compiled.diagnostics]
    errors = [d for d in verify_instructions(compiled.instructions, compiled.source) if d.severity == "error"]
    assert errors == []
    assert explained_text(name, compiled) == READINGS[name]


@pytest.mark.parametrize("head,text", REJECTED, ids=[h.split()[0] for h, _ in REJECTED])
def test_rejected_with_located_error(head, text):
    name, code, where = head.split()
    compiled = compile_mission(text, name)
    diagnostics = list(compiled.diagnostics)
    if compiled.ok:
        diagnostics += verify_instructions(compiled.instructions, compiled.source)
    errors = [d for d in diagnostics if d.severity == "error"]
    assert errors, f"{name} compiled and verified without an error"
    first = errors[0]
    assert (first.code, f"{first.span.line}:{first.span.column}") == (code, where), first.message
    assert first.help, "every error says how to fix it"


MISSIONS = sorted((FOLDER / "missions").glob("*.txt"))


@pytest.mark.parametrize("path", MISSIONS, ids=[p.stem for p in MISSIONS])
def test_a_thesis_mission_in_other_words_is_the_same_graph(path):
    """corpus/paraphrases/missions/NAME[.N].txt says corpus/NAME.txt in other words ("the wall in
    front is more than 40 inches away", "keep following the right wall", "set … equal to …"):
    the same instructions, only their sources differ."""
    from conftest import ROOT

    def graph(text):
        compiled = compile_mission(text)
        assert compiled.ok, [d.message for d in compiled.diagnostics]
        return [{k: v for k, v in ins.items() if k != "source"} for ins in compiled.instructions]

    original = (ROOT / "corpus" / f"{path.name.split('.')[0]}.txt").read_text(encoding="utf-8")
    assert graph(path.read_text(encoding="utf-8")) == graph(original)


def _prose(path) -> tuple[list[str], str] | None:
    """A mission written as prose (a capital, full stops, no `Step N:` labels to split): its header
    lines and its text as one paragraph."""
    lines = path.read_text(encoding="utf-8").splitlines()
    body = [line.strip() for line in lines if line.strip() and not line.startswith("#")]
    text = " ".join(body)
    if not text[:1].isupper() or "." not in text or re.search(r"(?i)\bstep \d", text):
        return None
    return [line for line in lines if line.startswith("#")], text


PROSE = [path for path in MISSIONS if _prose(path)]


@pytest.mark.parametrize("width", [60, 80, 100])
@pytest.mark.parametrize("path", PROSE, ids=[p.stem for p in PROSE])
def test_a_prose_mission_wrapped_at_any_width_is_the_same_graph(path, width):
    """Prose wrapped by an editor breaks lines anywhere: `Now follow the maze` / `with the
    measurement value until you see the` / `orange ball.` ended at the first break (its next line
    had no full stop), and `… stays below` / `50 inches.` at the number."""
    import textwrap

    header, text = _prose(path)
    wrapped = "\n".join(header + textwrap.wrap(text, width)) + "\n"
    compiled, alone = compile_mission(wrapped), compile_mission(path.read_text(encoding="utf-8"))
    assert compiled.ok, [f"{d.code} {d.span.line}:{d.span.column} {d.message}" for d in compiled.diagnostics
                         if d.severity == "error"]
    assert [{k: v for k, v in i.items() if k != "source"} for i in compiled.instructions] == \
        [{k: v for k, v in i.items() if k != "source"} for i in alone.instructions]


# words that change what a sentence does wherever they stand: one of them put into an accepted
# sentence must give another program or an error, never the same program with the word dropped
MEANINGFUL = ["not", "never", "no", "don't", "twice", "3 times", "unless", "until", "if", "or", "behind", "backward",
              "left", "right", "slowly", "half", "except", "without", "before", "after",
              "--"]  # a comment in SQL's or Lua's marks: E227, never a dash dropped as punctuation
ONE_LINERS = [text for _, text in ACCEPTED if "\n" not in text.strip() and len(text) < 120]


def _program(text):
    compiled = compile_mission(text)
    return [{k: v for k, v in ins.items() if k != "source"} for ins in compiled.instructions] if compiled.ok else None


@settings(max_examples=2000, deadline=None)
@given(st.sampled_from(ONE_LINERS), st.sampled_from(MEANINGFUL), st.integers(0, 60))
@example("move forward 2 feet; turn left; stop\n", "before", 28)  # `before stop`: no clause, so no order read
def test_a_meaningful_word_is_never_dropped(text, word, where):
    spots = [start for _, start, _ in words_of(text)] + [len(text.rstrip(". \n"))]
    at = spots[where % len(spots)]
    before, after = [w for w, _, _ in words_of(text[:at])], [w for w, _, _ in words_of(text[at:])]
    said = {part for w, _, _ in words_of(text) for part in w.split("-")}
    if {"back", "backward", "backwards", "reverse", "backing"} & said:  # ("Back up. Keep going until you hit
        # the wall": the kept drive is backward, and the wall hit the one behind, already)
        said |= {"backward"} if {"keep", "going", "continue"} & said else set()
        said |= {"behind"} if {"hit", "reach", "bump", "crash", "touch"} & said else set()
    if word in said or (word, after[:1]) == ("or", ["else"]) or before[-2:-1] == ["stop"]:
        return  # said again ("follow the right-hand wall right"), `or else`, what a stop stops ("stop moving backward")
    mutated = text[:at].rstrip() + " " + word + " " + text[at:].lstrip()
    program = _program(mutated)
    assert program is None or program != _program(text), mutated


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(ACCEPTED + REJECTED), st.sampled_from(ACCEPTED + REJECTED), st.sampled_from(["\n", ". ", " "]))
@example(("a", "move forward for 2 seconds\n"), ("b", "Step one: turn left.\nStep 2 - stop.\n"), ". ")  # TypeError once
def test_any_two_cases_in_a_row_compile_or_fail_with_located_help(first, second, between):
    """Each case read after another (a sentence before a broken one, one running into the next)
    compiles or fails with errors that say how to fix them, never an internal error: `move
    forward` before `keep turning right 5 degrees then until …` once raised IndexError."""
    compiled = compile_mission(first[1].rstrip("\n") + between + second[1])
    errors = [d for d in compiled.diagnostics if d.severity == "error"]
    assert compiled.ok != bool(errors) and all(d.help and d.span.line >= 1 for d in errors)


# what a sentence may take from the one before it: `it`, `again`, `keep going` (its drive's way), a
# `when` after a bare turn (the turn goes on until then), `otherwise`, `also`, `first`, `go back`, `carry on`
_FROM_BEFORE = {"it", "that", "this", "again", "keep", "going", "continue", "continuing", "first", "back", "otherwise",
                "else", "also", "when", "whenever", "once", "soon", "do", "so", "repeat", "to", "carry"}
_STANDALONE = [text.strip() for _, text in ACCEPTED if "\n" not in text.strip() and len(text) < 100
               and not text.rstrip().endswith(":") and ":" not in text]


def _readings(text):
    compiled = compile_mission(text + "\n")
    return [step.reading for step in explain(compiled.statements, compiled.instructions, compiled.source.text,
                                             compiled.sentences)] if compiled.ok else None


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(_STANDALONE), st.sampled_from(_STANDALONE), st.booleans(), st.sampled_from([". ", "\n", "\n\n"]))
@example("wait 2.5 s.", "if you see the ball, stop", True, ". ")
@example("turn left quickly.", "move forward 18 in", True, ". ")
@example("KEEP TURNING RIGHT IN 5-DEGREE STEPS UNTIL THE ORANGE BALL IS VISIBLE", "wait 2.5 s", False, "\n")
def test_two_sentences_read_as_each_alone(first, second, capital, between):
    """A sentence after another, on its line or the next, reads as it does alone, unless it refers
    back (`it`, `again`, `keep going`, `otherwise`, …): `wait 2.5 s. If you see the ball, stop.`
    read as one sentence (Punkt took `s.` for an initial) and put the wait in the `if`; after `turn
    left quickly.` the `i` of `quickly` made `18 in` a closing quote, with no unit; and a line in
    capitals ran on into `wait 2.5 s` below it, its decimal point taken for a wrapped sentence's
    full stop, and the wait went into the loop."""
    if {w for w, _, _ in words_of(second.lower())} & _FROM_BEFORE:
        return
    second = second[0].upper() + second[1:] if capital else second
    joined = first.rstrip(".") + ". " + second if between == ". " else first + between + second
    alone, after, joint = _readings(first), _readings(second), _readings(joined)
    if alone is not None and after is not None and joint is not None:
        assert joint == alone + after


@settings(max_examples=200, deadline=None)
@given(st.lists(st.sampled_from(_STANDALONE), min_size=2, max_size=3), st.integers(25, 90))
@example(["dodge the obstacle", "MOVE FORWARD 2 FEET", "turn left"], 24)
@example(["stop", "MOVE FORWARD FOR 2 SECONDS, THEN TURN LEFT"], 18)
@example(["look left. as long as the left distance is below 40 inches, drive forward. stop."] * 2, 74)
@example(["Make a 90 degree turn to the left, then take a 45-degree right turn.", "drive forward for another two seconds",
          "look left. as long as the left distance is below 40 inches, drive forward. stop."], 61)
def test_a_paragraph_wrapped_at_any_width_is_never_another_program(said, width):
    """Sentences written as a paragraph and wrapped at a width read as the paragraph does, or are
    an error (where a break leaves either reading open), never another program: in capitals a
    line's capital starts no sentence, so `MOVE FORWARD` / `FOR 2 SECONDS, THEN TURN LEFT.` is one
    (it was a drive with no end, then 2 s of left turns); a line of prose whose own sentences start
    in lower case (`as long as the left distance is below 40 inches, drive` / `forward. stop.`)
    is prose still when another sentence of its paragraph starts with a capital."""
    import textwrap

    if any({w for w, _, _ in words_of(x.lower())} & _FROM_BEFORE for x in said[1:]):
        return
    paragraph = " ".join((x[0].upper() + x[1:]).rstrip(".") + "." for x in said)
    whole = _program(paragraph)
    if whole is not None:
        wrapped = _program("\n".join(textwrap.wrap(paragraph, width)))
        assert wrapped is None or wrapped == whole, textwrap.wrap(paragraph, width)


PHRASES = sorted(" ".join(phrase) for phrase in load_lexicon().phrases)


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(ACCEPTED), st.sampled_from(PHRASES), st.integers(0, 60))
def test_any_key_phrase_anywhere_compiles_or_fails_with_located_help(case, phrase, where):
    """A key term where it does not belong (`keep waiting until …`, `repeatedly wait …` once
    reached the lowering as a kept wait: an internal error) is read or refused, never a crash."""
    text = case[1]
    spots = [start for _, start, _ in words_of(text)] + [len(text)]
    at = spots[where % len(spots)]
    compiled = compile_mission(text[:at] + phrase + " " + text[at:])
    errors = [d for d in compiled.diagnostics if d.severity == "error"]
    assert compiled.ok != bool(errors) and all(d.help for d in errors)


# Words no sentence ends with
UNFINISHED = {"and", "or", "but", "then", "if", "unless", "while", "until", "when", "the", "a", "an", "than", "for",
              "at", "by", "from", "with"}


@settings(max_examples=500, deadline=None)
@given(st.sampled_from(ONE_LINERS), st.booleans(), st.integers(1, 60))
@example("turn left if the car can turn left. otherwise, turn right.\n", True, 1)
@example("i want you to turn left\n", True, 0)  # `I` alone on its line is a word, not a line in capitals
def test_a_sentence_wrapped_onto_the_next_line_is_the_same_program(text, as_prose, where):
    """A line break where the sentence cannot end (after `and`, `the`, …), or in prose (a capital,
    a full stop) before a word in lower case, is no sentence end: split there, `… get the left
    distance and` / `move the car forward` put the move after the loop. In prose, before a
    condition that heads actions after a comma, it may be either (E219)."""
    text = text.strip()
    if as_prose:
        text = text[0].upper() + text[1:].rstrip(".") + "."
    words = words_of(text)
    at = words[1 + where % (len(words) - 1)][1] if len(words) > 1 else 0
    before = text[:at].rstrip()
    if not (before.split()[-1:] and before.split()[-1].lower() in UNFINISHED
            or as_prose and text[at:at + 1].islower() and not before.endswith((".", "!", "?", ":", ";"))):
        return
    wrapped = before + "\n" + text[at:]
    sentence_rest = re.split(r"[!?]|\.(?!\d)", text[at:])[0]  # (a comma in a later sentence heads nothing here)
    if as_prose and re.match(r"(?i)(if|unless|while|until|when|whenever|once|as long as|as soon as)\b", sentence_rest) \
            and (sentence_rest.partition(",")[2].split()[:1] or ["and"])[0].lower() not in {"and", "then", "or", "but", "after", "next"} \
            and before.split()[-1].lower() not in UNFINISHED and not before.endswith(","):
        # the next line could head its actions as a sentence of its own: which is the user's to say
        assert [d.code for d in compile_mission(wrapped).diagnostics if d.severity == "error"][:1] == ["E219"], wrapped
        return
    assert _program(wrapped) == _program(text), wrapped


# (how `look for the ball by …` says a motion, how a command says it)
SEARCH_MOTIONS = [("turning right 5 degrees", "turn right 5 degrees"), ("turning the car left 10 degrees",
                  "turn the car left 10 degrees"), ("moving forward 6 inches", "move forward 6 inches"),
                  ("turning right", "turn right"), ("veering left", "veer left"), ("rotating left 15°", "rotate left 15°"),
                  ("following the maze", "follow the maze"), ("hugging the right wall", "hug the right wall"),
                  ("using the left-hand rule", "use the left-hand rule"), ("slowly turning left 10 degrees",
                                                                          "slowly turn left 10 degrees")]


@settings(max_examples=300, deadline=None)
@given(st.sampled_from(["look for", "search for", "hunt for", "Looking for"]), st.sampled_from(["ball", "orange ball"]),
       st.sampled_from(SEARCH_MOTIONS), st.booleans(), st.sampled_from(["", ", then stop", ". stop", " and stop",
                                                                         ", then move backward 10 inches"]))
def test_looking_for_the_ball_by_a_motion_is_the_motion_until_the_ball_is_seen(verb, ball, motion, at_a_time, after):
    """`look for the ball by A` is `A until the camera sees the ball`, what follows it included: the
    same program, or for both the same refusal (a drive's own length before `until`)."""
    by, said = motion
    step = " at a time" if at_a_time else ""
    searched = _program(f"{verb} the {ball} by {by}{step}{after}.")
    assert searched == _program(f"{said}{step} until the camera sees the ball{after}.")


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(["make ", "take ", ""]), st.sampled_from([(1, "one"), (1, "1"), (2, "two"), (3, "3"), (4, "four")]),
       st.sampled_from(["left", "right"]), st.sampled_from(["", "move forward 10 inches, then ", "wait 2 seconds and "]))
def test_counted_turns_are_that_many_turns(verb, count, side, before):
    """`make two left turns`, `… then 3 right turns`, `one left turn`: that many turns to that side."""
    number, said = count
    turns = f"{said} {side} turn" + ("s" if number > 1 else "")
    times = f" {number} times" if number > 1 else ""
    assert _program(f"{before}{verb}{turns}.") == _program(f"{before}turn {side}{times}.") is not None


@settings(max_examples=200, deadline=None)
@given(st.sampled_from([("forward", "forward"), ("fwd", "forward"), ("backward", "backward"), ("back", "backward"),
                        ("left", "left"), ("right", "right")]),
       st.sampled_from(["2 seconds", "1 foot", "10 inches", "45 degrees", ""]),
       st.sampled_from(["", ", then stop", " and turn left"]))
def test_a_sentence_that_starts_with_a_direction_is_the_motion_that_goes_that_way(direction, amount, after):
    """A list's `forward 2 seconds`, `back 1 foot`, `right 45 degrees`: the drive or the turn that
    goes that way; a side with no angle, or a drive by an angle, is no program (E203, E204)."""
    said, way = direction
    verb = "move" if way in ("forward", "backward") else "turn"
    plain = _program(f"{verb} {way} {amount}{after}.")
    if verb == "turn" and not amount.endswith("degrees"):
        plain = None  # `Right, now turn left` is no turn to the right
    assert _program(f"{said} {amount}{after}.") == plain


@settings(max_examples=200, deadline=None)
@given(st.sampled_from(["turn left", "turn left 45 degrees", "move forward 1 foot", "move backward for 2 seconds",
                        "pan the camera left", "veer left for 2 seconds", "stop"]),
       st.sampled_from(["Then", "And then", "And"]), st.sampled_from(["left", "right", "forward", "back", "up"]),
       st.sampled_from(["", " 2 seconds", " 1 foot", " 30 degrees"]))
def test_a_direction_that_starts_the_next_sentence_is_read_as_in_one_sentence(motion, then, direction, amount):
    """`Turn left. Then right.` is `turn left, then right`: the direction takes the verb of the
    motion before it, or is the same error (E203: that verb cannot go that way, or no amount)."""
    apart = _program(f"{motion}. {then} {direction}{amount}.")
    assert apart == _program(f"{motion}, {then.lower()} {direction}{amount}.")
    if motion.startswith("turn left") and direction == "right" and not amount:
        assert apart is not None or motion.endswith("degrees")  # (45 degrees before: the same angle? E203)


# accepted cases that are one plain action (no condition, count, list or reference to a sentence before)
_PLAIN_WORDS = ("if ", "while ", "until ", "when ", "unless ", "otherwise", "repeat", "times", "twice", "keep", ":",
                "then", " and ", ",", "as long", "once", "again", "after", "before", "not", "n't", "sure")
_ONE_ACTION = [text.strip().rstrip(".") for _, text in ACCEPTED if "\n" not in text.strip() and len(text) < 60
               and not re.search(r"[.!?;]", text.strip().rstrip(".!"))
               and not any(word in text.lower() for word in _PLAIN_WORDS)]


@settings(max_examples=150, deadline=None)
@given(st.sampled_from(_ONE_ACTION), st.sampled_from(_ONE_ACTION), st.integers(0, 3))
@example("turn left", "move forward for 2 seconds", 2)
def test_after_and_before_run_the_actions_in_the_order_they_happen(first, second, form):
    """`After you A, B`, `B after you A`, `Before you B, A`, `A before you B` are the program of `A. B.`, or an error;
    never the actions in another order (in mid-sentence once the stop of `…, then stop` went first)."""
    a, b = first[0].lower() + first[1:], second[0].lower() + second[1:]
    text = (f"After you {a}, {b}.", f"{b} after you {a}.", f"Before you {b}, {a}.", f"{a} before you {b}.")[form]
    written = _program(text)
    assert written is None or written == _program(f"{a}. {b}."), text

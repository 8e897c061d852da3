"""Error texts as a user sees them (snapshots), and inputs that must never raise."""

import os
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from nlgraph.compiler import compile_mission
from nlgraph.diagnostics import render

SNAPSHOTS = Path(__file__).parent / "snapshots"

CASES = {
    "comma": "while the left distance is less than 40 units, get the left distance move the car forward",
    "missing_number": "if the left distance is less than",
    "key_match": "turn the car purple",
    "no_key_terms": "hello there",
    "typo": "move foward for 2 seconds",
    "closest_match": "turn the car the wall left",
    "extra_word": "move forward quickly for 2 seconds please zorbly",
    "otherwise_without_if": "otherwise, stop",
    "then_in_a_loop": "until the camera sees the ball, turn right 5 degrees, then move forward 1 foot",
    "otherwise_after_when": "when the car can turn left, turn the car left. otherwise, move forward for 2 seconds",
    "otherwise_if_after_otherwise": "if the forward distance is less than 20 inches, stop\notherwise, turn left\n"
                                    "otherwise if the forward distance is less than 40 inches, turn right",
    "negative_time": "move forward for -2 seconds",
    "speed_over_100": "set the speed of the car to 150",
    "if_without_action": "if the car can turn left.",
    "wrong_unit_move": "move forward 90 degrees",
    "set_sensor": "set the left distance to 20",
    "follow_which_wall": "follow the wall",
    "empty": "",
    "comments_only": "# nothing here\n",
    "again_after_an_angle": "turn left 45 degrees. move forward 1 foot. turn left again.",
    "prohibition": "don't move forward if the front distance is less than 10 inches",
    "repeat_this": "move forward 2 feet and turn left. repeat this 3 times.",
    "sideways": "move the car to the left for 2 seconds",
    "while_moving": "turn left while moving forward",
    "after_an_action": "turn left and stop after you turn right",
    "pan_until": "pan the camera left until you see the ball",
    "otherwise_in_the_if_body": "if you see the ball:\n  stop\n  otherwise:\n    turn left\n",
    "tabs_and_spaces": "if you see the ball:\n\tif the front distance is less than 10 inches:\n\t\tstop\n        turn left\n",
    "several_errors": "turn left\notherwise, stop\nmove forward for -1 seconds\nset the speed to 101\n",
    "repeat_that": "move forward 1 foot. turn left. repeat that.",
    "later": "2 seconds later, turn left",
    "at_the_same_time": "move forward, turning left",
}


def rendered(text: str) -> str:
    result = compile_mission(text, "mission.txt")
    return "\n".join(render(d, result.source) for d in result.diagnostics) + "\n"


@pytest.mark.parametrize("name", sorted(CASES))
def test_error_text_snapshot(name):
    path = SNAPSHOTS / f"{name}.txt"
    text = rendered(CASES[name])
    if os.environ.get("NLGRAPH_UPDATE_SNAPSHOTS"):
        path.write_text(text, encoding="utf-8")
    assert path.exists(), f"no snapshot {path.name}: write it with NLGRAPH_UPDATE_SNAPSHOTS=1 and review it"
    assert text == path.read_text(encoding="utf-8")


def test_every_error_is_located_and_has_help():
    for name, text in CASES.items():
        result = compile_mission(text, "mission.txt")
        for d in result.diagnostics:
            assert d.span.line >= 1 and d.span.column >= 1, name
            assert d.help, (name, d.code)


@pytest.mark.parametrize("indent", ["\t", "\t\t", "  \t", "\t "])
def test_the_caret_stands_under_the_word_on_a_line_indented_with_tabs(indent):
    text = f"if the car can turn left:\n{indent}turn the car purple\n"
    out = rendered(text).splitlines()
    shown = next(line for line in out if line.startswith("2 | "))
    caret = out[out.index(shown) + 1]
    assert "\t" not in shown + caret  # a terminal's tab width would move the caret off the word
    assert shown[caret.index("^"):].startswith("purple")


def test_a_typo_still_compiles():
    result = compile_mission("move foward for 2 seconds")
    assert result.ok and result.instructions[0]["movement"]["direction"] == "forward"
    assert [d.code for d in result.diagnostics] == ["W101"]


def test_several_errors_are_all_reported():
    codes = [d.code for d in compile_mission(CASES["several_errors"]).diagnostics]
    assert codes == ["E210", "E301", "E302"]


WORDS = ["the", "car", "move", "forward", "turn", "left", "right", "if", "while", "until", "when",
         "otherwise", "also", "not", "can", "see", "ball", "camera", "pan", "get", "set", "distance",
         "measurement", "value", "to", "than", "greater", "less", "30", "2.5", "inches", "seconds",
         "degrees", ",", ".", "\n", "follow", "wall", "maze", "avoid", "stop", "and", "then", "is", "zzz"]


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(WORDS), max_size=40))
def test_random_word_salad_never_raises(words):
    text = " ".join(words)
    result = compile_mission(text)
    if "zzz" in words:  # an unknown word is never skipped: it is an error
        assert not result.ok and any(d.code in ("E207", "E208") for d in result.diagnostics)
    if result.ok:
        assert result.instructions and all(d.severity == "warning" for d in result.diagnostics)
    else:
        assert result.instructions == [] and all(d.span.line >= 1 for d in result.diagnostics)


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_random_text_never_raises(text):
    compile_mission(text)


def _corpus_texts() -> list[str]:
    """The thesis missions, and the accepted paraphrases (many more sentence forms)."""
    from paraphrases import FOLDER, cases
    corpus = Path(__file__).parent.parent / "corpus"
    return [p.read_text(encoding="utf-8") for p in sorted(corpus.glob("*.txt"))] + \
        [text for _, text in cases(FOLDER / "accepted.txt")]


@settings(max_examples=400, deadline=None)
@given(st.sampled_from(_corpus_texts()),
       st.integers(min_value=0, max_value=10_000), st.sampled_from(["delete", "duplicate", "swap", "insert"]),
       st.sampled_from(WORDS + ["twice", "keep", "wait", "repeat", "3 times", "for", "after", "once", "again"]))
def test_mutated_corpus_never_raises(text, position, how, word):
    """Mutations of every accepted sentence form, not only the thesis's missions."""
    tokens = text.split(" ")
    i = position % len(tokens)
    if how == "delete":
        tokens.pop(i)
    elif how == "duplicate":
        tokens.insert(i, tokens[i])
    elif how == "swap" and i + 1 < len(tokens):
        tokens[i], tokens[i + 1] = tokens[i + 1], tokens[i]
    else:
        tokens.insert(i, word)
    compile_mission(" ".join(tokens))


def test_deep_nesting_and_huge_sentences_do_not_raise():
    deep = "while the camera can not see the ball, " * 300 + "move forward"
    result = compile_mission(deep)
    assert not result.ok and result.diagnostics[0].code == "E207"
    nested = ", ".join(["if the forward distance is less than 30 inches"] * 40) + ", stop"
    assert compile_mission(nested).ok
    assert compile_mission("turn left.\n" * 5000).ok


def test_every_lexicon_phrase_in_every_place_never_raises():
    """Each phrase of the lexicon (and each filler word) alone, first, last and after a
    measurement: a phrase whose handling looks back at the words before it ("that reading",
    `it`) met a sentence with none before it and raised."""
    from nlgraph.grammar.lexicon import load_lexicon

    lexicon = load_lexicon()
    for phrase in sorted(" ".join(words) for words in lexicon.phrases):
        for text in (phrase, f"{phrase} move forward", f"move forward {phrase}",
                     f"get the left distance and {phrase} the measurement value", f"Get the left distance. {phrase}"):
            compile_mission(text)


def test_a_missing_comma_names_the_action_before_it_not_its_condition():
    """E201 quotes the action the comma belongs after: `get the left distance`, not the loop's
    condition and the action together."""
    compiled = compile_mission("while the left distance is less than 40 units get the left distance move the car forward")
    (error,) = [d for d in compiled.diagnostics if d.severity == "error"]
    assert error.code == "E201"
    assert "between `get the left distance` and `move`" in error.message, error.message


@pytest.mark.parametrize("text,unit", [("turn left 90", "`degrees`"), ("move forward 10", "`inches`"),
                                       ("wait 5", "a unit: `seconds`")])
def test_a_number_without_its_unit_names_the_units_its_verb_takes(text, unit):
    (error,) = [d for d in compile_mission(text).diagnostics if d.severity == "error"]
    assert error.code == "E203" and unit in error.message and "percent" not in error.message, error.message

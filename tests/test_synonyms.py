"""Every phrase the lexicon gives a condition word, put where the word stands in a sentence, must
run the program the word runs: a synonym that the code around it did not know (`til`, `whilst`,
`as long as`, `up until` after `again` or `at a time`) refused English that has one reading, and
one could as well run another program."""

from __future__ import annotations

import pytest

from nlgraph.compiler import compile_mission
from nlgraph.grammar.lexicon import load_lexicon

TEMPLATES = {
    "UNTIL": ["Turn right 5 degrees at a time {w} you see the ball.",
              "Move forward {w} the forward distance is less than 10 inches.",
              "{W} you see the ball, turn right 5 degrees.",
              "Keep turning right 5 degrees {w} you see the ball. Then stop.",
              "Move forward 1 foot. Turn left. Move forward again {w} there is a wall ahead.",
              "Turn right 5 degrees repeatedly {w} you see the ball.",
              "Follow the left wall {w} you see the ball."],
    "WHILE": ["Turn right 5 degrees at a time {w} you cannot see the ball.",
              "{W} the forward distance is more than 10 inches, move forward.",
              "Move forward {w} the forward distance is more than 10 inches.",
              "Keep turning right 5 degrees {w} you cannot see the ball.",
              "Move forward 1 foot. Turn left. Move forward again {w} there is no wall ahead.",
              "Turn right in 5 degree steps {w} the ball is not in view.",
              "Follow the left wall {w} you cannot see the ball."],
    "IF": ["{W} there is a wall ahead, turn left.",
           "Turn left {w} there is a wall ahead.",
           "{W} you see the ball, stop. Otherwise, turn left."],
    "WHEN": ["Move forward. {W} you see the ball, stop.",
             "Move forward and stop {w} you see the ball.",
             "Turn right. {W} you see the ball, stop."],
    "UNLESS": ["{W} there is a wall ahead, move forward 1 foot.",
               "Move forward 1 foot {w} there is a wall ahead."],
}
CANONICAL = {"UNTIL": "until", "WHILE": "while", "IF": "if", "WHEN": "when", "UNLESS": "unless"}


def _program(text: str) -> list[dict] | None:
    compiled = compile_mission(text, "synonym")
    if not compiled.ok:
        return None
    return [{k: v for k, v in i.items() if k not in ("source", "span", "line", "text")} for i in compiled.instructions]


@pytest.mark.parametrize("token", sorted(TEMPLATES))
def test_each_synonym_of_a_condition_word_runs_what_the_word_runs(token):
    lexicon = load_lexicon()
    synonyms = sorted(" ".join(phrase) for phrase, meaning in lexicon.phrases.items()
                      if [t for t, _ in meaning] == [token])
    assert len(synonyms) > 2, f"the lexicon has no synonyms of {token}"
    different = []
    for template in TEMPLATES[token]:
        word = CANONICAL[token]
        expected = _program(template.format(w=word, W=word.capitalize()))
        assert expected is not None, template
        for synonym in synonyms:
            text = template.format(w=synonym, W=synonym[:1].upper() + synonym[1:])
            program = _program(text)
            if program != expected:
                different.append(f"{text}  ({'an error' if program is None else 'another program'})")
    assert not different, "these did not run the canonical word's program:\n" + "\n".join(different)

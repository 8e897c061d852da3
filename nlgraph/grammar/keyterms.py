"""Sentence → key-term tokens (thesis §4.2.1), longest phrase first, with typo correction."""

from __future__ import annotations

import re
from dataclasses import dataclass

from nlgraph.diagnostics import Diagnostic, Source, Span, warn
from nlgraph.grammar.lexicon import Lexicon
from nlgraph.grammar.sentences import Sentence

_WORD = re.compile(r"-?\d+(?:\.\d+)?|\.\d+|[A-Za-z]+(?:['’][A-Za-z]+)?(?:-[A-Za-z]+)*|[^\sA-Za-z\d]")

_UNITS = {"zero": 0, "one": 1, "two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7,
          "eight": 8, "nine": 9, "ten": 10, "eleven": 11, "twelve": 12, "thirteen": 13,
          "fourteen": 14, "fifteen": 15, "sixteen": 16, "seventeen": 17, "eighteen": 18,
          "nineteen": 19, "half": 0.5}
_TENS = {"twenty": 20, "thirty": 30, "forty": 40, "fourty": 40, "fifty": 50, "sixty": 60,
         "seventy": 70, "eighty": 80, "ninety": 90}


@dataclass(frozen=True, slots=True)
class KeyTerm:
    type: str
    value: str
    span: Span
    text: str


def words_of(text: str) -> list[tuple[str, int, int]]:
    """Lower-cased words, numbers and punctuation of `text`, with offsets."""
    return [(m.group().lower().replace("’", "'"), m.start(), m.end()) for m in _WORD.finditer(text)]


def _number_word(word: str) -> float | None:
    parts = word.split("-")
    if len(parts) == 2 and parts[0] in _TENS and parts[1] in _UNITS:
        return _TENS[parts[0]] + _UNITS[parts[1]]
    if word in _UNITS:
        return _UNITS[word]
    if word in _TENS:
        return _TENS[word]
    return None


def _read_number(words, i) -> tuple[float, int] | None:
    """A number written as digits or words ("thirty five", "one hundred and twenty") at words[i]."""
    word = words[i][0]
    if word[0].isdigit() or (word[0] in "-." and len(word) > 1):
        try:
            return float(word), i + 1
        except ValueError:  # a digit-like symbol such as "²"
            return None
    if word not in _UNITS and word not in _TENS and "-" not in word:
        return None
    value = _number_word(word)
    if value is None:
        return None
    j = i + 1
    if j < len(words) and words[j][0] == "hundred":
        value *= 100
        j += 1
        if j + 1 < len(words) and words[j][0] == "and" and _number_word(words[j + 1][0]) is not None:
            j += 1
    if value >= 20 and value % 10 == 0 and j < len(words):
        unit = _number_word(words[j][0])
        if unit is not None and 0 < unit < 10:
            value += unit
            j += 1
    if value >= 100 and j < len(words):
        rest = _number_word(words[j][0])
        if rest is not None and rest < 100:
            value += rest
            j += 1
            if rest >= 20 and j < len(words):
                unit = _number_word(words[j][0])
                if unit is not None and 0 < unit < 10:
                    value += unit
                    j += 1
    if j + 1 < len(words) and words[j][0] == "point" and re.fullmatch(r"\d+", words[j + 1][0]):
        value += float("0." + words[j + 1][0])
        j += 2
    return float(value), j


def keyterms(sentence: Sentence, source: Source, lexicon: Lexicon) -> tuple[list[KeyTerm], list[Diagnostic]]:
    """The key terms of one sentence. Unknown words become warnings: misspelt key terms are
    corrected (did-you-mean), other words are ignored, so a near-fit sentence still compiles."""
    base = sentence.span.start
    if "\n" in sentence.text:
        def span_of(start: int, end: int) -> Span:
            return source.span(base + start, base + end)
    else:  # one line: columns follow from the sentence's own position
        line, column = sentence.span.line, sentence.span.column

        def span_of(start: int, end: int) -> Span:
            return Span(base + start, base + end, line, column + start, line, column + end)
    words = words_of(sentence.text)
    if words and words[-1][0] in {".", "!", "?"}:
        words = words[:-1]
    terms: list[KeyTerm] = []
    diagnostics: list[Diagnostic] = []
    i = 0
    while i < len(words):
        number = _read_number(words, i)
        if number is not None:
            value, j = number
            span = span_of(words[i][1], words[j - 1][2])
            terms.append(KeyTerm("NUMBER", repr(value), span, source.text[span.start:span.end]))
            i = j
            continue
        matched = False
        for n, phrase in lexicon.by_first_word.get(words[i][0], ()):
            if i + n > len(words) or any(words[i + k][0] != phrase[k] for k in range(1, n)):
                continue
            meaning = lexicon.phrases[phrase]
            span = span_of(words[i][1], words[i + n - 1][2])
            text = source.text[span.start:span.end]
            terms.extend(KeyTerm(t, v, span, text) for t, v in meaning)
            i += n
            matched = True
            break
        if matched:
            continue
        word, start, end = words[i]
        span = span_of(start, end)
        meaning = None
        fixed = lexicon.correction(word)
        if fixed is not None:
            meaning = lexicon.phrases.get((fixed,))
        if meaning:
            diagnostics.append(warn("W101", f"unknown word `{word}`, read as `{fixed}`", span,
                                    f"did you mean `{fixed}`? Correct the spelling to silence this warning"))
            terms.extend(KeyTerm(t, v, span, word) for t, v in meaning)
        elif word in {".", "!", "?", "'", '"', "(", ")", "-"}:
            pass
        else:
            diagnostics.append(warn("W102", f"ignored word `{word}`: it is not a key term", span,
                                    "remove it, or add it to a lexicon file (see docs/lexicon.md)"))
        i += 1
    return terms, diagnostics

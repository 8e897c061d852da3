"""Phrases defined in the mission text (the thesis's macros, §4.2.2, made writable by the user, as
Inform 7's "To …" phrases are): `To patrol: move forward 24 inches, turn around.`

A definition is a sentence `To NAME: BODY` (the body on the same line), or a line `To NAME:` with
its body on the lines indented under it. A definition runs only where its name is used as an
action (`patrol`, `patrol three times`, `if …, patrol`).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from nlgraph.diagnostics import Diagnostic, Source, Span, fail
from nlgraph.grammar.lexicon import Lexicon
from nlgraph.grammar.sentences import Sentence
from nlgraph.grammar.words import words_of

_HEAD = re.compile(r"\s*to\s+([^:,.]+?)\s*:\s*", re.IGNORECASE)
MAX_NAME_WORDS = 4


@dataclass(frozen=True, slots=True)
class Definition:
    name: str  # its words, lower case, joined by spaces
    name_span: Span
    body: tuple[Sentence, ...]
    span: Span  # the whole definition


def _heads_or_uses(sentence: Sentence, name: str) -> bool:
    """Whether a sentence is surely not more of phrase `name`'s body: it defines another phrase, or
    uses this one (a phrase cannot run itself)."""
    words = [w for w, _, _ in words_of(sentence.text)]
    named = [w for w, _, _ in words_of(name)]
    return _HEAD.match(sentence.text) is not None or \
        any(words[k:k + len(named)] == named for k in range(len(words) - len(named) + 1))


def split_definitions(sentences: list[Sentence], source: Source, lexicon: Lexicon
                      ) -> tuple[list[Definition], list[Sentence], list[Diagnostic]]:
    """The mission's phrase definitions, the sentences that are not part of one, and the errors
    in the definitions' names (a key term, a repeated name)."""
    definitions: list[Definition] = []
    rest: list[Sentence] = []
    errors: list[Diagnostic] = []
    k = 0
    while k < len(sentences):
        sentence = sentences[k]
        head = _HEAD.match(sentence.text)
        if head is None:
            rest.append(sentence)
            k += 1
            continue
        start = sentence.span.start
        name_span = source.span(start + head.start(1), start + head.end(1))
        body: list[Sentence] = []
        remainder = sentence.text[head.end():]
        if remainder.strip():
            offset = start + head.end()
            body.append(Sentence(remainder, source.span(offset, sentence.span.end), sentence.paragraph, sentence.indent))
            after = sentences[k + 1] if k + 1 < len(sentences) else None
            if after is not None and after.span.line == sentence.span.end_line and not _heads_or_uses(after, head.group(1)):
                # "To patrol: move forward 2 feet. Turn around.": in the phrase, or run now?
                errors.append(fail("E225", f"`{after.text}` follows a phrase's body on its line: part of the phrase, "
                                   "or run where it stands?", after.span,
                                   "a body written after the colon ends with its sentence; to put more in the phrase, "
                                   "join its actions with commas (`To patrol: move forward 2 feet, turn around.`) or "
                                   "write them on lines indented under `To …:`; to run this now, put it on a line of "
                                   "its own"))
        k += 1
        if not remainder.strip():
            while k < len(sentences) and sentences[k].indent > sentence.indent:
                body.append(sentences[k])
                k += 1
        end = body[-1].span if body else sentence.span
        span = sentence.span.to(end)
        name = " ".join(w for w, _, _ in words_of(head.group(1)))
        problem = _name_problem(name, lexicon, definitions)
        if problem:
            errors.append(fail("E230", problem, name_span,
                               "choose a name made of words that are not key terms, e.g. `To patrol: …`"))
        elif not body:
            errors.append(fail("E203", f"missing information: the phrase `{name}` has no body", name_span,
                               f"write what it does after the colon, e.g. `To {name}: move forward 24 inches, "
                               "turn around.`, or on lines indented under it"))
        else:
            definitions.append(Definition(name, name_span, tuple(body), span))
    return definitions, rest, errors


def _name_problem(name: str, lexicon: Lexicon, earlier: list[Definition]) -> str | None:
    words = name.split()
    if not words:
        return "a phrase needs a name: `To NAME: …`"
    if len(words) > MAX_NAME_WORDS or not all(w.isalpha() for w in words):
        return f"`{name}` cannot name a phrase: use one to {MAX_NAME_WORDS} plain words"
    clash = next((w for w in words if lexicon.phrases.get((w,))), None)  # filler words may be part of a name
    if clash is not None:
        return f"`{name}` cannot name a phrase: `{clash}` is already a key term, so sentences using it would be ambiguous"
    if any(d.name == name for d in earlier):
        return f"the phrase `{name}` is defined twice"
    return None


def with_phrases(lexicon: Lexicon, definitions: list[Definition]) -> Lexicon:
    """A lexicon in which each defined name reads as a PHRASE term (this compile only)."""
    if not definitions:
        return lexicon
    return lexicon.extended({tuple(d.name.split()): (("PHRASE", d.name),) for d in definitions})

"""The whole compiler: mission text → sentences → key terms → parse → IR → macros → instructions.

`compile_mission` raises nothing but CompileError, and only when there are errors; warnings come
back with the result. Each sentence is compiled on its own so one bad sentence does not hide the
diagnostics of the others.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from nlgraph.context import CompileContext, context_for
from nlgraph.diagnostics import CompileError, Diagnostic, Source, Span, fail, has_errors, warn
from nlgraph.gcpause import paused_gc
from nlgraph.grammar.correct import correct
from nlgraph.grammar.keyterms import NOTHING_BEFORE, keyterms
from nlgraph.grammar.terms import CONDITION_WORDS, UNKNOWN, KeyTerm
from nlgraph.grammar.parse import accepted_after
from nlgraph.grammar.questions import answered, asked
from nlgraph.grammar.lexicon import Lexicon, load_lexicon
from nlgraph.grammar.words import words_of
from nlgraph.grammar.sentences import (Sentence, foreign_comments, header_directive, header_look_alikes, list_numbering,
                                       mixed_indentation, sentences, trailing_comments, world_directive,
                                       wrapped_conditions)
from nlgraph.instruction import Instruction
from nlgraph.ir import nodes as ir
from nlgraph.ir.blocks import ParsedSentence, blocks
from nlgraph.ir.build import build, last_motion
from nlgraph.ir.expand import expand
from nlgraph.ir.lower import lower
from nlgraph.ir.phrases import split_definitions, with_phrases
from nlgraph.vocabulary import MAX_TURNING_RADIUS

MAX_SENTENCE_TERMS = 400


@dataclass(slots=True)
class Compiled:
    source: Source
    program: ir.Program | None  # after macro expansion
    instructions: list[Instruction]
    diagnostics: list[Diagnostic] = field(default_factory=list)
    statements: tuple[ir.Statement, ...] = ()  # as the user wrote them: macros not expanded
    sentences: tuple[Span, ...] = ()

    @property
    def ok(self) -> bool:
        return not has_errors(self.diagnostics)


def _parse(group: list[Sentence], source: Source, context: CompileContext,
           diagnostics: list[Diagnostic]) -> list[ParsedSentence]:
    """Each sentence on its own (one bad sentence does not hide the others' diagnostics)."""
    lexicon = context.lexicon
    parsed: list[ParsedSentence] = []
    before, paragraph = NOTHING_BEFORE, None  # what `it` or `again` may refer to ("… If it is …")
    previous = None  # the last motion said before in the paragraph ("Turn left. Then right.")
    inline_head: Sentence | None = None  # "Repeat until C: A." with more said after it on its line
    for k, sentence in enumerate(group):
        if sentence.paragraph != paragraph:
            before, paragraph, previous = NOTHING_BEFORE, sentence.paragraph, None
        said_before = before
        terms = keyterms(sentence, source, lexicon, before=said_before)
        following = group[k + 1] if k + 1 < len(group) else None
        if following is not None and following.paragraph == paragraph and answered(following.text):
            terms = asked(terms, sentence.text) or terms  # "Can the car turn left? If so, turn left."
        if len(terms) > MAX_SENTENCE_TERMS:  # before any work that grows with the sentence
            diagnostics.append(fail("E207", f"sentence too long ({len(terms)} words; the limit is "
                                    f"{MAX_SENTENCE_TERMS})", sentence.span,
                                    "split it into several sentences with full stops"))
            continue
        terms, notes = correct(sentence, source, lexicon, terms, context.suggestions, said_before)
        if inline_head is not None and sentence.span.line == inline_head.span.end_line and terms \
                and terms[0].type not in ("OTHERWISE", "AND", "ALSO"):
            diagnostics.append(_after_an_inline_body(inline_head, sentence))  # the sentence is still read
        inline_head = sentence if _opens_an_inline_body(terms) else None
        before = before.after(terms, sentence.opens_block)
        diagnostics.extend(notes)
        if has_errors(notes):
            continue
        if _introduces_a_list(terms):
            if sentence is group[-1]:
                diagnostics.append(fail("E203", f"missing information: `{sentence.text.strip()}` says steps follow, "
                                        "and none do", sentence.span, "write the steps after it, or remove the line"))
            continue
        try:
            items, also, notes = build(terms, source, sentence.span, previous)
            ignored = _ignored_words(sentence, notes)
            if ignored:  # the reading W103 names: the sentence without the words, its readings made again
                items, also, retried = build(keyterms(sentence, source, lexicon, ignored, said_before), source,
                                             sentence.span, previous)
                notes = [d for d in notes if d.code == "W103"] + retried
            diagnostics.extend(notes)
            previous = last_motion(items) or previous
        except CompileError as error:
            diagnostics.extend(error.diagnostics)
            continue
        if_so = terms[0].type == "ALSO" and terms[0].value == "if so"
        parsed.append(ParsedSentence(tuple(items), also, sentence.paragraph, sentence.span, sentence.indent,
                                     sentence.opens_block, if_so))
    return parsed


def _introduces_a_list(terms: list[KeyTerm]) -> bool:
    """"The following steps:", "Steps:", "Do the following:": words that only say steps come, and a
    colon. The steps after it are read as they stand; it adds none of its own."""
    return bool(terms) and all(t.type == "COMMA" for t in terms) and terms[-1].text == ":"


def _ignored_words(sentence: Sentence, notes: list[Diagnostic]) -> dict[int, str]:
    """The words a closest match (W103) left out, as `keyterms` leaves them out: the readings of
    nlgraph/grammar/rewrite.py ran with them in place, and may have read the words around them
    otherwise ("follow the left wall, to stop when …" is no `, stop when`)."""
    spans = [(d.span.start - sentence.span.start, d.span.end - sentence.span.start) for d in notes if d.code == "W103"]
    return {start: "" for _, start, _ in words_of(sentence.text) if any(a <= start < b for a, b in spans)}


def _opens_an_inline_body(terms) -> bool:
    """A loop's or condition's head, a colon, and its body on the same line ("Repeat until the
    camera sees the ball: turn right 5 degrees.")."""
    return len(terms) > 2 and terms[0].type in CONDITION_WORDS | {"REPEAT", "KEEP"} \
        and any(t.type == "COMMA" and t.text == ":" for t in terms[1:-1])


def _after_an_inline_body(head: Sentence, sentence: Sentence) -> Diagnostic:
    """E225: a sentence after a block whose body follows its colon on the same line. The body ends
    with its sentence (thesis §4.2.1), so this one would run after the block — which the colon,
    and the line, say it may not."""
    return fail("E225", f"`{sentence.text}` follows a block's body on its line: part of the block, or after it?",
                sentence.span, "a body written after the colon ends with its sentence; to put more in the block, "
                "write its sentences on lines indented under the head (or join them with commas); to run this after "
                f"it, start it with `then` or put it on a line of its own (the block: `{head.text}`)")


def _instruction_comments(source: Source, lexicon: Lexicon) -> list[Diagnostic]:
    """W105 for a comment after an instruction made only of key terms: nlgraph skips it, and the
    user may not know (`move forward # then turn left` only moves; `move forward # slowly` moves at
    the usual speed). A comment in prose (a word that is no key term) is quiet."""
    found = []
    for comment in trailing_comments(source):
        terms = keyterms(comment, source, lexicon)
        if not terms or len(terms) > MAX_SENTENCE_TERMS or any(t.type == UNKNOWN for t in terms):
            continue
        accepted = accepted_after(terms)
        reads_as = "an instruction" if accepted is not None and "$END" in accepted else "part of an instruction"
        found.append(warn("W105", f"this comment reads as {reads_as} (`{comment.text}`), and nlgraph "
                          "skips everything after `#`", comment.span,
                          "remove the `#` to run it, or reword the comment"))
    return found


def _reread(diagnostics: list[Diagnostic], notes: list[Diagnostic]) -> list[Diagnostic]:
    """`diagnostics` and `blocks`' `notes`, where a W104 of the notes (a comparison read again after
    the sentence before's drive) replaces the sentence's own W104 at its span."""
    reread = {d.span for d in notes if d.code == "W104"}
    return [d for d in diagnostics if not (d.code == "W104" and d.span in reread)] + notes


def front_end(source: Source, lexicon: Lexicon | CompileContext) -> tuple[list[ir.Statement], list[Diagnostic], list[Span]]:
    """Text → nested statements with macros still unexpanded (phrase definitions as `Define`
    statements where they stand), every diagnostic found, and the span of every sentence."""
    context = lexicon if isinstance(lexicon, CompileContext) else context_for(lexicon)
    diagnostics: list[Diagnostic] = []
    found = sentences(source)
    diagnostics.extend(wrapped_conditions(found, source))
    diagnostics.extend(mixed_indentation(found, source))
    definitions, rest, notes = split_definitions(found, source, context.lexicon)
    diagnostics.extend(notes)
    context = context.with_lexicon(with_phrases(context.lexicon, definitions))
    parsed = _parse(rest, source, context, diagnostics)
    statements, notes = blocks(parsed)
    diagnostics = _reread(diagnostics, notes)
    spans = [p.span for p in parsed]
    for definition in definitions:
        body, notes = blocks(_parse(list(definition.body), source, context, diagnostics))
        diagnostics = _reread(diagnostics, notes)
        # where it stands in the text, without reordering the statements around it
        at = next((k for k, s in enumerate(statements) if s.span.start > definition.span.start), len(statements))
        statements.insert(at, ir.Define(definition.name, tuple(body), definition.span))
        spans.append(definition.span)
    return statements, diagnostics, sorted(spans, key=lambda s: s.start)


def _macro_front_end(context: CompileContext):
    def compile_template(text: str) -> list[ir.Statement]:
        cached = context.templates.get(text)
        if cached is not None:
            return cached
        statements, diagnostics, _ = front_end(Source("<macro>", text), context)
        errors = [d for d in diagnostics if d.severity == "error" or d.code in ("W101", "W103")]
        if errors:
            first = errors[0]
            raise CompileError([fail("E223", f"a macro template in grammars/macros.yaml does not compile: "
                                     f"{first.message} (in `{text.strip()[:80]}`)", Span(0, 0),
                                     "fix the template text in grammars/macros.yaml")])
        context.templates[text] = statements
        return statements

    return compile_template


_IN_PLACE = (("in", "place"), ("on", "the", "spot"))


def _pivots(source: Source, sentence_spans: list[Span]) -> tuple[Span, ...]:
    """Where the mission's sentences (the front end's spans) say a turn is `in place` or `on the
    spot` (filler to the grammar: every turn pivots, unless the rover turns in arcs, which must then
    be refused); a comment saying so is not read."""
    found: list[Span] = []
    lowered = source.text.lower()
    if "place" not in lowered and "spot" not in lowered:
        return ()  # (most missions: no pass over the sentences' words)
    for span in sentence_spans:
        words = words_of(source.text[span.start:span.end])
        for k in range(len(words)):
            for phrase in _IN_PLACE:
                if tuple(w for w, _, _ in words[k:k + len(phrase)]) == phrase:
                    found.append(source.span(span.start + words[k][1], span.start + words[k + len(phrase) - 1][2]))
    return tuple(found)


def _turning_radius(source: Source) -> tuple[float | None, list[Diagnostic]]:
    """The mission's `# turning-radius: N` line (inches; 0 turns in place): the rover it was written
    for, which `nlgraph run` drives unless --turning-radius says otherwise; E004 if it is no such number."""
    found = header_directive(source.text, "turning-radius")
    if found is None:
        return None, []
    value, start = found
    number = value.removesuffix("inches").removesuffix("in").strip()
    try:
        radius = float(number)
    except ValueError:
        radius = math.nan
    if not (math.isfinite(radius) and 0 <= radius <= MAX_TURNING_RADIUS):
        return None, [fail("E004", f"`# turning-radius: {value}` is not a number of inches from 0 to "
                                   f"{MAX_TURNING_RADIUS:g}", source.span(start, start + len(value)),
                           "write e.g. `# turning-radius: 10` (the thesis's car) or `# turning-radius: 0` "
                           "(turns in place, the default)")]
    return radius, []


@paused_gc
def compile_mission(text: str, name: str = "<input>", lexicon: Lexicon | None = None) -> Compiled:
    """Compile a mission; the result holds instructions (empty when there are errors) and diagnostics."""
    context = context_for(lexicon or load_lexicon())
    source = Source(name, text)
    statements, diagnostics, sentence_spans = front_end(source, context)
    diagnostics.extend(_instruction_comments(source, context.lexicon))  # the user's text only, not macro templates
    turning_radius, refused = _turning_radius(source)
    diagnostics.extend(refused)
    pivots = _pivots(source, sentence_spans)
    if turning_radius and pivots:
        diagnostics.append(fail("E226", f"`{source.text[pivots[0].start:pivots[0].end]}` asks for a turn in place, and "
                                f"this mission is written for a car that turns in arcs (`# turning-radius: "
                                f"{turning_radius:g}`)", pivots[0], "leave out the `# turning-radius:` line (the rover "
                                "then pivots on every turn), or the words"))
    diagnostics.extend(list_numbering(source))
    diagnostics.extend(header_look_alikes(source))
    foreign = foreign_comments(source)
    # what the foreign comment says is no instruction to report on: E227 says why it is read at all
    diagnostics = [d for d in diagnostics if not any(f.span.line == d.span.line and d.span.start >= f.span.start
                                                     for f in foreign)] + foreign
    diagnostics.sort(key=lambda d: (d.span.start, d.severity != "error"))
    if not any(not isinstance(s, ir.Define) for s in statements) and not has_errors(diagnostics):
        diagnostics.append(fail("E200", "the mission has no instructions", source.span(0, 0),
                                "write one instruction per line, e.g. `move forward for 2 seconds`"))
    if has_errors(diagnostics):
        return Compiled(source, None, [], diagnostics)
    try:
        expanded = expand(statements, _macro_front_end(context))
    except CompileError as error:
        return Compiled(source, None, [], diagnostics + error.diagnostics)
    program = ir.Program(tuple(expanded), source.span(0, len(text)), world_directive(text), turning_radius, pivots)
    return Compiled(source, program, lower(program, source), diagnostics, tuple(statements), tuple(sentence_spans))

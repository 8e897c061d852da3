"""Unknown words → a corrected key term (W101) or a located error (E208); never a dropped word.

A word that is neither a key term nor filler may be a misspelt key term. It is corrected only
when exactly one meaning among the closest lexicon words makes the sentence fit the grammar at
that position; otherwise the word is an error whose did-you-mean lists only words the grammar can
take there. Unknown words are settled left to right, each tested up to the next unknown one.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Callable

from nlgraph.diagnostics import Diagnostic, Source, fail, warn
from nlgraph.grammar.keyterms import NOTHING_BEFORE, Before, keyterms
from nlgraph.grammar.terms import REFUSED, UNKNOWN, KeyTerm
from nlgraph.grammar.lexicon import Lexicon, is_common_word
from nlgraph.grammar.parse import accepted_after, describe_expected
from nlgraph.grammar.sentences import Sentence

MAX_SHOWN = 6
MAX_REPORTED = 5  # unknown words reported one by one in a sentence; the rest are counted


def _fits_up_to_next_unknown(terms: list[KeyTerm]) -> bool:
    unknown = next((k for k, t in enumerate(terms) if t.type == UNKNOWN), None)
    accepted = accepted_after(terms if unknown is None else terms[:unknown])
    return accepted is not None and (unknown is not None or "$END" in accepted)


def _invisible(text: str) -> str | None:
    """The first character of `text` that shows as nothing or as a blank (a zero-width space, a
    no-break space that is not one, a control character), named, or None."""
    hidden = next((c for c in text if unicodedata.category(c)[0] in "CZ"), None)
    return None if hidden is None else f"U+{ord(hidden):04X} ({unicodedata.name(hidden, 'unnamed').lower()})"


def _prefixed(word: str, key_term: str) -> bool:
    """Whether `word` is `key_term` (or its start) with two or more letters before it."""
    stem = key_term[:-1] if key_term.endswith("e") else key_term
    at = word.find(stem)
    return at >= 2 and word[:at].isalpha()


def correct(sentence: Sentence, source: Source, lexicon: Lexicon, terms: list[KeyTerm],
            suggestions: Callable[[str], tuple[tuple[int, str], ...]],
            before: Before = NOTHING_BEFORE) -> tuple[list[KeyTerm], list[Diagnostic]]:
    """The sentence's terms with every UNKNOWN settled, plus W101 warnings or E208 errors;
    `suggestions(word)` gives the lexicon words a misspelling may have meant (a cached
    close_words). A common English word is never corrected: the user wrote a word, and most
    likely meant it. `before` is what `it` and `again` may refer to (keyterms)."""
    if not any(t.type in (UNKNOWN, REFUSED) for t in terms):
        return terms, []
    diagnostics: list[Diagnostic] = []
    replaced: dict[int, str] = {}
    failed = False
    unknown = [t for t in terms if t.type in (UNKNOWN, REFUSED)]
    for number, term in enumerate(unknown):
        if failed and number >= MAX_REPORTED:
            rest = len(unknown) - number
            diagnostics.append(fail("E208", f"{rest} more unknown word{'s' * (rest != 1)} in this sentence",
                                    term.span, "fix the words above first; each must be a key term or filler"))
            break
        current = keyterms(sentence, source, lexicon, replaced, before) if replaced and not failed else terms
        if current is not terms:  # a word corrected before may have made this one part of a phrase
            now = next((t for t in current if t.span.start == term.span.start), None)
            if now is None or now.type not in (UNKNOWN, REFUSED):
                continue  # "lefft distance": `left distance` once `lefft` reads as `left`
        if term.type == REFUSED:  # the lexicon's value says what to write instead
            failed = True
            diagnostics.append(fail("E208", f"`{term.text}` here asks for something nlgraph does not guess",
                                    term.span, term.value))
            continue
        invisible = _invisible(term.text)
        if invisible is not None:  # `unknown word ``` would show nothing between the quotes
            failed = True
            diagnostics.append(fail("E208", f"an invisible character, {invisible}, stands where a word goes",
                                    term.span, "delete it (it often comes with text copied from a web page or a word "
                                    "processor), or put a space there"))
            continue
        if failed:  # the sentence is wrong already: say what the word is, without retrying the grammar
            diagnostics.append(fail("E208", f"unknown word `{term.text}`: it is not a key term, and nlgraph "
                                    "does not guess what it means", term.span,
                                    "remove the word, or add it to a lexicon file (docs/lexicon.md)"))
            continue
        offset = term.span.start - sentence.span.start
        position = next(k for k, t in enumerate(current) if t.span.start == term.span.start)
        accepted = accepted_after(current[:position])
        fitting: list[tuple[int, str, tuple]] = []
        for distance, word in suggestions(term.value):
            trial = keyterms(sentence, source, lexicon, {**replaced, offset: word}, before)
            meaning = tuple((t.type, t.value) for t in trial if t.span.start == term.span.start)
            if accepted is not None and meaning and meaning[0][0] in accepted and _fits_up_to_next_unknown(trial):
                fitting.append((distance, word, meaning))
        best = [f for f in fitting if f[0] == fitting[0][0]] if fitting else []
        english = bool(best) and is_common_word(term.text)
        # "decelerate" is not a misspelt "accelerate", nor "unfollow" of "follow": a word that is a
        # key term with letters put before it is another word (often its opposite), not a typo
        derived = next((w for _, w, _ in best if _prefixed(term.text.lower(), w)), None)
        if best and len({meaning for _, _, meaning in best}) == 1 and not english and derived is None:
            word = best[0][1]
            replaced[offset] = word
            diagnostics.append(warn("W101", f"unknown word `{term.text}`, read as `{word}`", term.span,
                                    f"did you mean `{word}`? Correct the spelling to silence this warning"))
            continue
        failed = True
        if derived is not None and not english:
            diagnostics.append(fail("E208", f"unknown word `{term.text}`: not a key term, and not read as `{derived}`, "
                                    "which it only contains", term.span,
                                    f"if you meant `{derived}`, write that; otherwise reword the sentence with key "
                                    "terms (docs/lexicon.md)"))
            continue
        if english:
            options = " or ".join(f"`{w}`" for _, w, _ in best[:MAX_SHOWN])
            diagnostics.append(fail("E208", f"unknown word `{term.text}`: an English word, but not a key term, so "
                                    f"nlgraph does not read it as {options}", term.span,
                                    f"if you meant {options}, write that; otherwise reword the sentence "
                                    "with key terms (docs/lexicon.md)"))
            continue
        if best:
            options = ", ".join(f"`{w}`" for _, w, _ in best[:MAX_SHOWN])
            help_text = f"did you mean one of {options}? Write the word you mean"
        elif accepted:
            help_text = (f"nlgraph expects {describe_expected(accepted)} here; remove the word, or add it to a "
                         "lexicon file (docs/lexicon.md)")
        else:
            help_text = "remove the word, or add it to a lexicon file (docs/lexicon.md)"
        diagnostics.append(fail("E208", f"unknown word `{term.text}`: it is not a key term, and nlgraph "
                                "does not guess what it means", term.span, help_text))
    if failed:
        return terms, diagnostics
    return keyterms(sentence, source, lexicon, replaced, before), diagnostics

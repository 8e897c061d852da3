"""What one lexicon's compiles share: the frozen lexicon and the caches that depend only on it
(spelling suggestions, compiled macro templates, the common English words never corrected).
Passed explicitly, never module state; the same lexicon object gets the same context, so
repeated compiles reuse the caches."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

from nlgraph.data import read_data
from nlgraph.grammar.lexicon import Lexicon, close_words


@dataclass(eq=False)
class CompileContext:
    lexicon: Lexicon
    templates: dict[str, list] = field(default_factory=dict)  # macro template text -> statements
    _suggestions: dict[str, tuple[tuple[int, str], ...]] = field(default_factory=dict)
    _english: list[frozenset[str]] = field(default_factory=list)  # read on first need: most compiles never do

    def suggestions(self, word: str) -> tuple[tuple[int, str], ...]:
        """(edit distance, word) pairs a misspelt `word` may have meant, closest first."""
        found = self._suggestions.get(word)
        if found is None:
            found = self._suggestions[word] = close_words(word, self.lexicon)
        return found

    def is_english_word(self, word: str) -> bool:
        """Whether `word` is a common English word (grammars/common_words.txt): such a word is never
        read as a key term it happens to be close to."""
        if not self._english:
            lines = read_data("grammars", "common_words.txt").splitlines()
            self._english.append(frozenset(w.strip().lower() for w in lines if w.strip() and not w.startswith("#")))
        return word.lower() in self._english[0]

    def with_lexicon(self, lexicon: Lexicon) -> CompileContext:
        """For a lexicon this one extends (a mission's own phrases): fresh suggestions, the same
        macro templates (which cannot use a mission's phrases) and English words."""
        if lexicon is self.lexicon:
            return self
        return CompileContext(lexicon, self.templates, _english=self._english)


@lru_cache(maxsize=8)
def context_for(lexicon: Lexicon) -> CompileContext:
    return CompileContext(lexicon)

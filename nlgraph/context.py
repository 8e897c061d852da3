"""What one lexicon's compiles share: the frozen lexicon and the caches that depend only on it
(spelling suggestions, compiled macro templates). Passed explicitly, never module state; the
same lexicon object gets the same context, so repeated compiles reuse the caches."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

from nlgraph.grammar.lexicon import Lexicon, close_words


@dataclass(eq=False)
class CompileContext:
    lexicon: Lexicon
    templates: dict[str, list] = field(default_factory=dict)  # macro template text -> statements
    _suggestions: dict[str, tuple[tuple[int, str], ...]] = field(default_factory=dict)

    def suggestions(self, word: str) -> tuple[tuple[int, str], ...]:
        """(edit distance, word) pairs a misspelt `word` may have meant, closest first."""
        found = self._suggestions.get(word)
        if found is None:
            found = self._suggestions[word] = close_words(word, self.lexicon)
        return found

    def with_lexicon(self, lexicon: Lexicon) -> CompileContext:
        """For a lexicon this one extends (a mission's own phrases): fresh suggestions, the same
        macro templates, which cannot use a mission's phrases."""
        if lexicon is self.lexicon:
            return self
        return CompileContext(lexicon, self.templates)


@lru_cache(maxsize=8)
def context_for(lexicon: Lexicon) -> CompileContext:
    return CompileContext(lexicon)
